#include "FrameIO.h"

#include <algorithm>

#include <functional>
#include <mutex>

#include <itkImage.h>
#include <itkPNGImageIOFactory.h>
#include <itkRGBAPixel.h>

#include "Error.h"
#include "ImageIO.h"
#include "ItkSupport.h"

namespace segrc
{

namespace
{
template<typename Pixel>
void Write2D(const std::string& path,
             int width,
             int height,
             const std::function<Pixel(std::size_t)>& at)
{
  using ImageType = itk::Image<Pixel, 2>;
  auto image = ImageType::New();
  typename ImageType::RegionType region;
  region.SetSize(0, static_cast<itk::SizeValueType>(width));
  region.SetSize(1, static_cast<itk::SizeValueType>(height));
  image->SetRegions(region);
  image->Allocate();
  Pixel* out = image->GetBufferPointer();
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      // Frame row 0 is the bottom; file row 0 is the top.
      const auto from =
        static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
      const auto to = static_cast<std::size_t>(height - 1 - y) * static_cast<std::size_t>(width) +
                      static_cast<std::size_t>(x);
      out[to] = at(from);
    }
  }
  itkbridge::Write(image.GetPointer(), path);
}
} // namespace

void WritePng(const std::vector<std::uint8_t>& pixels,
              int width,
              int height,
              int channels,
              const std::string& path)
{
  RegisterImageFormats();
  // Once: every registration adds another factory to ITK's global list, which each later write
  // then searches (a 3600-frame turntable slowed from 110 to 1 frame/s).
  static std::once_flag once;
  std::call_once(once, [] { itk::PNGImageIOFactory::RegisterOneFactory(); });
  if (channels != 1 && channels != 4)
  {
    throw Error(path + ": a PNG is written from 1 (grey) or 4 (RGBA) channels, not " +
                std::to_string(channels));
  }
  if (pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                         static_cast<std::size_t>(channels))
  {
    throw Error(path + ": the picture's size does not match its pixels");
  }
  if (channels == 1)
  {
    Write2D<std::uint8_t>(path, width, height, [&](std::size_t p) { return pixels[p]; });
    return;
  }
  Write2D<itk::RGBAPixel<std::uint8_t>>(path,
                                        width,
                                        height,
                                        [&](std::size_t p)
                                        {
                                          itk::RGBAPixel<std::uint8_t> c;
                                          for (unsigned k = 0; k < 4; ++k)
                                          {
                                            c[k] = pixels[4 * p + k];
                                          }
                                          return c;
                                        });
}

void WriteFrameBuffer(const Frame& frame, const std::string& buffer, const std::string& path)
{
  RegisterImageFormats();
  if (buffer == "value")
  {
    Write2D<float>(path, frame.width, frame.height, [&](std::size_t p) { return frame.value[p]; });
  }
  else if (buffer == "depth")
  {
    Write2D<float>(
      path, frame.width, frame.height, [&](std::size_t p) { return frame.viewDepth[p]; });
  }
  else if (buffer == "sample-depth")
  {
    if (frame.sampleDepth.empty())
    {
      throw Error(path + ": alpha compositing has no sample depth (it is MIP/MinIP's)");
    }
    Write2D<float>(
      path, frame.width, frame.height, [&](std::size_t p) { return frame.sampleDepth[p]; });
  }
  else if (buffer == "id")
  {
    Write2D<std::int32_t>(
      path, frame.width, frame.height, [&](std::size_t p) { return frame.object[p]; });
  }
  else
  {
    throw Error("unknown frame buffer \"" + buffer + "\" (value, depth, sample-depth or id)");
  }
}

void StraightenAlpha(std::vector<std::uint8_t>& rgba)
{
  for (std::size_t a = 3; a < rgba.size(); a += 4)
  {
    const unsigned alpha = rgba[a];
    if (alpha == 0)
    {
      continue;
    }
    for (std::size_t k = a - 3; k < a; ++k)
    {
      rgba[k] = static_cast<std::uint8_t>(std::min(255u, (rgba[k] * 255u + alpha / 2) / alpha));
    }
  }
}

} // namespace segrc
