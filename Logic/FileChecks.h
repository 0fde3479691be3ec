#pragma once
// Private to Logic: what every reader checks before a library (or our own parser) trusts a
// file: how many bytes the file holds, how many a compressed stream really decompresses to, and
// the memory a header may ask for. Each check throws segrc::Error naming the file, the field and
// both numbers, so a lying header fails in milliseconds, before anything is allocated.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace segrc::files
{

/// The most pixel data (or point data) one file may claim: 16 GiB, and never more than three
/// quarters of this machine's memory. docs/UserGuide.md states it.
std::uint64_t MaxPayloadBytes();

/// Throws unless `bytes` is within MaxPayloadBytes(); `what` names the field ("DimSize").
void CheckPayloadSize(const std::string& path, const std::string& what, std::uint64_t bytes);

/// Throws unless `path` names a regular file (or a link to one): a folder, a named pipe (which
/// would block a reader until something writes to it), a device or a socket is refused with its
/// name and what it is. `role` ("vessel tree") is added to the message when given. Every reader
/// calls this before it opens a file.
void CheckRegularFile(const std::string& path, const std::string& role = "");

/// The size of a regular file; throws as CheckRegularFile does.
std::uint64_t FileSize(const std::string& path);

/// Reads a whole (small) file; throws when it holds more than `limit` bytes.
std::string ReadSmallFile(const std::string& path, std::uint64_t limit);

/// How a compressed stream is wrapped: zlib (MetaImage, VTK XML) or gzip (NRRD, .nii.gz, .gz).
enum class Wrapper
{
  Zlib,
  Gzip
};

/// The number of bytes the compressed stream starting at `offset` of the file decompresses to,
/// counted without keeping them; counting stops once `enough` bytes are seen (so a bomb costs no
/// more than the header claimed). Throws for a corrupt stream. Concatenated gzip members count
/// together, as gzip itself reads them.
std::uint64_t InflatedSize(const std::string& path,
                           std::uint64_t offset,
                           Wrapper wrapper,
                           std::uint64_t enough);

/// Throws "the file ends before its pixel data does" unless `available` >= `needed`.
void CheckComplete(const std::string& path,
                   const std::string& what,
                   std::uint64_t needed,
                   std::uint64_t available);

/// `a * b`, or an error naming `what` when it overflows 64 bits.
std::uint64_t Multiply(const std::string& path,
                       const std::string& what,
                       std::uint64_t a,
                       std::uint64_t b);

/// `s` without leading and trailing blanks, tabs and carriage returns.
std::string Trim(const std::string& s);

/// A header's text field split into words.
std::vector<std::string> Words(std::string_view text);

/// Parses a whole word as a finite number, or as an integer in [lo, hi]; anything else throws
/// an error naming the file and the field.
double Number(const std::string& path, const std::string& field, const std::string& word);
std::int64_t Integer(const std::string& path,
                     const std::string& field,
                     const std::string& word,
                     std::int64_t lo,
                     std::int64_t hi);

/// Lower-case copy.
std::string Lower(std::string text);
/// True when `text` ends with `suffix`, ignoring case.
bool EndsWith(const std::string& text, const std::string& suffix);

} // namespace segrc::files
