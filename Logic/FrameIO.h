#pragma once
/// @file FrameIO.h
/// @brief Writing rendered frames: PNG pictures and the raw value, depth and id buffers.
///
/// Files put the top row first, as pictures are viewed; frames (and VTK) keep the bottom row
/// first, so every writer here flips the rows.

#include <cstdint>
#include <string>
#include <vector>

#include "Renderer.h"
#include "segrc_logic_export.h"

namespace segrc
{

/// Writes 8-bit grey (1 channel) or RGBA (4 channels) pixels, bottom row first, as a PNG.
/// Turns premultiplied RGBA (what the renderer makes and the mapper lays over a window) into
/// the straight alpha PNG files hold, in place: the one conversion, at the file boundary.
SEGRC_LOGIC_EXPORT void StraightenAlpha(std::vector<std::uint8_t>& rgba);
SEGRC_LOGIC_EXPORT void WritePng(const std::vector<std::uint8_t>& pixels,
                                 int width,
                                 int height,
                                 int channels,
                                 const std::string& path);

/// Writes a frame's buffer as a 2-D image (NRRD, MetaImage, or any 2-D format ITK writes, by
/// extension): "value" (float32 MIP/MinIP value), "depth" (float32 view depth in mm of the
/// owner's front, +inf where nothing is drawn), "sample-depth" (float32 view depth in mm of the
/// sample that gave the MIP/MinIP value) or "id" (int32 scene object index, -1 where nothing is
/// drawn).
SEGRC_LOGIC_EXPORT void WriteFrameBuffer(const Frame& frame,
                                         const std::string& buffer,
                                         const std::string& path);

} // namespace segrc
