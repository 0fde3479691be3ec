#pragma once
// Private to the core: eight of a ray's trilinear samples at once, with AVX2, chosen at run time.
// SampleFour's SSE2 arithmetic already does four samples' positions, cells and weights at once,
// but it still reads the 32 corner pairs one by one and assembles them with shuffles; AVX2 does
// eight samples' arithmetic in the same number of instructions and reads each corner pair of
// all eight with one gather.
//
// Built for the baseline x86-64 (SSE2) like the rest of the library, the AVX2 code is kept to
// functions marked target("avx2") and used only when the processor reports AVX2: one library
// serves both kinds of machine. Nothing in it enables fused multiply-add, so every operation
// rounds as SampleInside's does and each sample is bit-identical to SampleInside's (and to
// SampleFour's) at the same t; TestSampleFour checks it where the processor has AVX2. For
// 16-bit and float images only (8-bit pairs would be read past the end of the image), and only
// while every voxel's index fits a gather's 32-bit lane.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

#include <glm/vec3.hpp>

#include "segrc_core_export.h"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define SEGRC_HAS_AVX2_PATH 1
#include <immintrin.h>
#else
#define SEGRC_HAS_AVX2_PATH 0
#endif

namespace segrc::raycast
{

/// What one trilinear sample costs on this machine, in ns, four at a time (SSE2) and eight at a
/// time (AVX2; 0 where there is none), both measured on the same small block of noise and the
/// same rays (about 2 ms in all, the fastest of three alternating rounds).
struct SamplePathTimes
{
  double four = 0.0;
  double eight = 0.0;
};
SEGRC_CORE_EXPORT SamplePathTimes MeasureSamplePaths();

/// Whether this processor has the eight-sample path (AVX2 reported by the processor and enabled
/// by the system).
inline bool HasEightWide()
{
#if SEGRC_HAS_AVX2_PATH
  // (__builtin_cpu_init first: the processor's features may not be read yet when a static
  // initializer of the host renders.)
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return has;
#else
  return false;
#endif
}

/// Whether samples go eight at a time in this process, decided once for the whole process (the
/// first call measures; every library and program that samples then takes the same path): where
/// the processor has AVX2 and eight at a time measured faster than four (MeasureSamplePaths).
/// The eight-wide path reads each corner pair of eight samples with one gather, and what a
/// gather costs differs between processors and their microcode: on one machine of this
/// project's kind eight at a time took a fifth to a third less time than four, on the same kind
/// of machine hours later half as long again. Either path gives the same samples bit for bit,
/// so the choice changes only the speed. The environment may force it: SEGRC_NO_AVX2 (four at a
/// time) or SEGRC_AVX2 (eight at a time where there is AVX2), for the tests of each path and to
/// time both on one machine.
SEGRC_CORE_EXPORT bool ChooseEightWide();

/// ChooseEightWide's answer, kept where it is asked (a span's samples ask it every time).
inline bool EightWide()
{
  static const bool wide = ChooseEightWide();
  return wide;
}

/// Whether an image of this type and these dimensions can be sampled eight at a time.
template<typename T>
bool EightWideFits(const glm::ivec3& n)
{
  constexpr bool type =
    std::is_same_v<T, std::int16_t> || std::is_same_v<T, std::uint16_t> || std::is_same_v<T, float>;
  return type && n.x > 1 &&
         static_cast<double>(n.x) * static_cast<double>(n.y) * static_cast<double>(n.z) <
           2147483000.0;
}

#if SEGRC_HAS_AVX2_PATH
namespace eight
{

/// The corner pairs (x = i and x = i + 1) at element index idx + offset of eight samples, as
/// floats: first the x = i corners, then the x = i + 1 ones.
template<typename T>
__attribute__((target("avx2"), always_inline)) inline void LoadPairs(const T* data,
                                                                     __m256i idx,
                                                                     __m256& at0,
                                                                     __m256& at1)
{
  if constexpr (std::is_same_v<T, float>)
  {
    at0 = _mm256_i32gather_ps(data, idx, 4);
    at1 = _mm256_i32gather_ps(data + 1, idx, 4);
  }
  else
  {
    // Both 16-bit voxels of a pair in one 32-bit lane (little-endian: x = i in the low half).
    const __m256i v = _mm256_i32gather_epi32(reinterpret_cast<const int*>(data), idx, 2);
    if constexpr (std::is_same_v<T, std::int16_t>)
    {
      at0 = _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(v, 16), 16));
      at1 = _mm256_cvtepi32_ps(_mm256_srai_epi32(v, 16));
    }
    else
    {
      at0 = _mm256_cvtepi32_ps(_mm256_and_si256(v, _mm256_set1_epi32(0xFFFF)));
      at1 = _mm256_cvtepi32_ps(_mm256_srli_epi32(v, 16));
    }
  }
}

__attribute__((target("avx2"), always_inline)) inline __m256 Lerp(__m256 a, __m256 b, __m256 w)
{
  return _mm256_add_ps(a, _mm256_mul_ps(w, _mm256_sub_ps(b, a)));
}

} // namespace eight

/// The trilinear samples at o + t[j] * d, j = 0..7, each equal to SampleInside's there; only
/// where EightWide() and EightWideFits<T>(n) hold. SampleFour's steps, eight lanes wide.
template<typename T>
__attribute__((target("avx2"), always_inline)) inline void SampleEight(const T* data,
                                                                       const glm::ivec3& n,
                                                                       const glm::dvec3& o,
                                                                       const glm::dvec3& d,
                                                                       const double t[8],
                                                                       float out[8])
{
  const __m256d t0 = _mm256_loadu_pd(t);
  const __m256d t1 = _mm256_loadu_pd(t + 4);
  __m256i cell[3];
  __m256 w[3];
  for (int a = 0; a < 3; ++a)
  {
    const __m256d oa = _mm256_set1_pd(o[a]);
    const __m256d da = _mm256_set1_pd(d[a]);
    const __m256d top = _mm256_set1_pd(static_cast<double>(n[a] - 1));
    const __m256d zero = _mm256_setzero_pd();
    // As in SampleFour: max(0, p) and min(n - 1, p) keep p when it is a NaN or -0.
    const __m256d c0 =
      _mm256_min_pd(top, _mm256_max_pd(zero, _mm256_add_pd(oa, _mm256_mul_pd(t0, da))));
    const __m256d c1 =
      _mm256_min_pd(top, _mm256_max_pd(zero, _mm256_add_pd(oa, _mm256_mul_pd(t1, da))));
    const __m128i i0 = _mm256_cvttpd_epi32(c0);
    const __m128i i1 = _mm256_cvttpd_epi32(c1);
    const __m256i i = _mm256_min_epi32(_mm256_inserti128_si256(_mm256_castsi128_si256(i0), i1, 1),
                                       _mm256_set1_epi32(n[a] > 1 ? n[a] - 2 : 0));
    cell[a] = i;
    const __m128 f0 =
      _mm256_cvtpd_ps(_mm256_sub_pd(c0, _mm256_cvtepi32_pd(_mm256_castsi256_si128(i))));
    const __m128 f1 =
      _mm256_cvtpd_ps(_mm256_sub_pd(c1, _mm256_cvtepi32_pd(_mm256_extracti128_si256(i, 1))));
    w[a] = _mm256_insertf128_ps(_mm256_castps128_ps256(f0), f1, 1);
  }
  // Every index is below n.x * n.y * n.z (EightWideFits keeps that in 32 bits).
  const __m256i base = _mm256_add_epi32(
    cell[0],
    _mm256_mullo_epi32(
      _mm256_set1_epi32(n.x),
      _mm256_add_epi32(cell[1], _mm256_mullo_epi32(_mm256_set1_epi32(n.y), cell[2]))));
  const int sy = n.y > 1 ? n.x : 0;
  const int sz = n.z > 1 ? n.x * n.y : 0;
  __m256 a0, a1, b0, b1, c0, c1, e0, e1;
  eight::LoadPairs(data, base, a0, a1);
  eight::LoadPairs(data, _mm256_add_epi32(base, _mm256_set1_epi32(sy)), b0, b1);
  eight::LoadPairs(data, _mm256_add_epi32(base, _mm256_set1_epi32(sz)), c0, c1);
  eight::LoadPairs(data, _mm256_add_epi32(base, _mm256_set1_epi32(sz + sy)), e0, e1);
  const __m256 r00 = eight::Lerp(a0, a1, w[0]);
  const __m256 r10 = eight::Lerp(b0, b1, w[0]);
  const __m256 r01 = eight::Lerp(c0, c1, w[0]);
  const __m256 r11 = eight::Lerp(e0, e1, w[0]);
  const __m256 s0 = eight::Lerp(r00, r10, w[1]);
  const __m256 s1 = eight::Lerp(r01, r11, w[1]);
  _mm256_storeu_ps(out, eight::Lerp(s0, s1, w[2]));
}
#endif

} // namespace segrc::raycast
