#pragma once
/// @file FuzzReader.h
/// @brief What every libFuzzer target does with an input: one reader, fed through a file.

#include <cstddef>
#include <cstdint>

namespace segrc::fuzz
{

/// The reader a fuzz target feeds (a file of the format's extension).
enum class Reader
{
  Image,        ///< segrc::ReadVolume
  Labels,       ///< segrc::ReadLabelLayers: a single or a layered label map (.seg.nrrd)
  Descriptions, ///< segrc::ReadLabelDescriptions
  Tubes,        ///< segrc::ReadTubeTree
  Study         ///< segrc::ReadStudyFile (the study file alone, not the files it names)
};

/// Writes the bytes to a file whose name ends in `extension` (".mha"; the same on every call of
/// a process) and reads it. A reader may only answer bad bytes with segrc::Error: any other
/// exception escapes and libFuzzer reports it, as it does crashes, hangs, leaks and runaway
/// memory. Returns 0, libFuzzer's "go on".
int ReadInput(Reader reader, const char* extension, const std::uint8_t* data, std::size_t size);

} // namespace segrc::fuzz
