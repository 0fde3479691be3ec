#pragma once
// Private to the core: four of a ray's trilinear samples at once. A MIP or deep ray spends
// nearly all its time sampling, and a sample's cost is mostly arithmetic (its position, clamp,
// cell and weights) rather than memory, so doing four samples' arithmetic in one set of SSE2
// instructions takes about a third less time than four scalar samples (measured on int16 rays
// through noise on this project's 2-core machine).
//
// Every operation is the scalar SampleInside's, in the same order and precision (SSE2 double
// and single arithmetic rounds exactly as scalar arithmetic does, and the build enables no fused
// multiply-add, which a compiler could apply to one form and not the other), so each sample is
// bit-identical to SampleInside's at the same t; TestSampleFour checks it on every pixel type.
// That keeps every path that samples one at a time (a short span's middle, gated and piece
// rendering) in agreement with this one. Without SSE2, or on a grid one voxel wide in x, the
// samples are taken one at a time.

#include <cstdint>
#include <cstring>
#include <type_traits>

#include <glm/vec3.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace segrc::raycast
{

template<typename T>
inline float SampleInside(const T* data, const glm::ivec3& n, const glm::dvec3& p);

#if defined(__SSE2__)
namespace four
{

/// Both voxels of a corner pair (x = i and i + 1, adjacent in memory) of four samples, as
/// floats: first the x = i corners, then the x = i + 1 ones.
template<typename T>
inline void LoadPairs(const T* const q[4], std::size_t offset, __m128& at0, __m128& at1)
{
  if constexpr (std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t>)
  {
    std::int32_t w[4];
    for (int j = 0; j < 4; ++j)
    {
      std::memcpy(&w[j], q[j] + offset, 4); // little-endian: x = i in the low half
    }
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w));
    if constexpr (std::is_same_v<T, std::int16_t>)
    {
      at0 = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_slli_epi32(v, 16), 16));
      at1 = _mm_cvtepi32_ps(_mm_srai_epi32(v, 16));
    }
    else
    {
      at0 = _mm_cvtepi32_ps(_mm_and_si128(v, _mm_set1_epi32(0xFFFF)));
      at1 = _mm_cvtepi32_ps(_mm_srli_epi32(v, 16));
    }
  }
  else
  {
    // 8-bit and float voxels: each corner converted on its own (as exact as any conversion).
    alignas(16) float f0[4];
    alignas(16) float f1[4];
    for (int j = 0; j < 4; ++j)
    {
      f0[j] = static_cast<float>(q[j][offset]);
      f1[j] = static_cast<float>(q[j][offset + 1]);
    }
    at0 = _mm_load_ps(f0);
    at1 = _mm_load_ps(f1);
  }
}

/// a + w * (b - a), SampleInside's lerp.
inline __m128 Lerp(__m128 a, __m128 b, __m128 w)
{
  return _mm_add_ps(a, _mm_mul_ps(w, _mm_sub_ps(b, a)));
}

} // namespace four
#endif

#if defined(__GNUC__)
#define SEGRC_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define SEGRC_ALWAYS_INLINE inline
#endif

/// The trilinear samples at o + t[j] * d, j = 0..3, each equal to SampleInside's there. Always
/// inlined: a call would pass the four t and the four values through memory, and the ray loop
/// that calls it is all there is around it.
template<typename T>
SEGRC_ALWAYS_INLINE void SampleFour(const T* data,
                                    const glm::ivec3& n,
                                    const glm::dvec3& o,
                                    const glm::dvec3& d,
                                    const double t[4],
                                    float out[4])
{
#if defined(__SSE2__)
  if (n.x > 1)
  {
    const __m128d t01 = _mm_loadu_pd(t);
    const __m128d t23 = _mm_loadu_pd(t + 2);
    alignas(16) std::int32_t cell[3][4];
    __m128 w[3];
    for (int a = 0; a < 3; ++a)
    {
      // std::min(std::max(p, 0), n - 1) keeps p when it is a NaN or -0, as max(0, p) and
      // min(n - 1, p) do (SSE returns the second operand then).
      const __m128d oa = _mm_set1_pd(o[a]);
      const __m128d da = _mm_set1_pd(d[a]);
      const __m128d top = _mm_set1_pd(static_cast<double>(n[a] - 1));
      const __m128d c01 =
        _mm_min_pd(top, _mm_max_pd(_mm_setzero_pd(), _mm_add_pd(oa, _mm_mul_pd(t01, da))));
      const __m128d c23 =
        _mm_min_pd(top, _mm_max_pd(_mm_setzero_pd(), _mm_add_pd(oa, _mm_mul_pd(t23, da))));
      // The cell, truncated as static_cast<int> does, and at most n - 2 (n - 1 on a flat axis
      // is 0, so it is never above n - 2 there).
      __m128i i = _mm_unpacklo_epi64(_mm_cvttpd_epi32(c01), _mm_cvttpd_epi32(c23));
      const __m128i last = _mm_set1_epi32(n[a] > 1 ? n[a] - 2 : 0);
      const __m128i over = _mm_cmpgt_epi32(i, last);
      i = _mm_or_si128(_mm_and_si128(over, last), _mm_andnot_si128(over, i));
      _mm_store_si128(reinterpret_cast<__m128i*>(cell[a]), i);
      const __m128d f01 = _mm_sub_pd(c01, _mm_cvtepi32_pd(i));
      const __m128d f23 = _mm_sub_pd(c23, _mm_cvtepi32_pd(_mm_unpackhi_epi64(i, i)));
      w[a] = _mm_movelh_ps(_mm_cvtpd_ps(f01), _mm_cvtpd_ps(f23));
    }
    const std::size_t sy = n.y > 1 ? static_cast<std::size_t>(n.x) : 0;
    const std::size_t sz =
      n.z > 1 ? static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) : 0;
    const T* q[4];
    for (int j = 0; j < 4; ++j)
    {
      q[j] = data + static_cast<std::size_t>(cell[0][j]) +
             static_cast<std::size_t>(n.x) *
               (static_cast<std::size_t>(cell[1][j]) +
                static_cast<std::size_t>(n.y) * static_cast<std::size_t>(cell[2][j]));
    }
    __m128 a0, a1, b0, b1, c0, c1, e0, e1;
    four::LoadPairs(q, 0, a0, a1);
    four::LoadPairs(q, sy, b0, b1);
    four::LoadPairs(q, sz, c0, c1);
    four::LoadPairs(q, sz + sy, e0, e1);
    const __m128 r00 = four::Lerp(a0, a1, w[0]);
    const __m128 r10 = four::Lerp(b0, b1, w[0]);
    const __m128 r01 = four::Lerp(c0, c1, w[0]);
    const __m128 r11 = four::Lerp(e0, e1, w[0]);
    const __m128 s0 = four::Lerp(r00, r10, w[1]);
    const __m128 s1 = four::Lerp(r01, r11, w[1]);
    _mm_storeu_ps(out, four::Lerp(s0, s1, w[2]));
    return;
  }
#endif
  for (int j = 0; j < 4; ++j)
  {
    out[j] = SampleInside(data, n, o + t[j] * d);
  }
}

} // namespace segrc::raycast
