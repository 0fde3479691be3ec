#include "FileChecks.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "Error.h"

namespace segrc::files
{

std::uint64_t MaxPayloadBytes()
{
  constexpr std::uint64_t kCeiling = 16ull << 30;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || pageSize <= 0)
  {
    return kCeiling;
  }
  const std::uint64_t memory =
    static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize);
  return std::min(kCeiling, memory / 4 * 3);
}

namespace
{
std::string Gib(std::uint64_t bytes)
{
  std::ostringstream s;
  s.precision(3);
  s << static_cast<double>(bytes) / static_cast<double>(1ull << 30) << " GiB";
  return s.str();
}
} // namespace

void CheckPayloadSize(const std::string& path, const std::string& what, std::uint64_t bytes)
{
  if (bytes > MaxPayloadBytes())
  {
    throw Error(path + ": " + what + " asks for " + std::to_string(bytes) + " bytes (" +
                Gib(bytes) + "), more than the " + Gib(MaxPayloadBytes()) +
                " one file may hold here");
  }
}

namespace
{
// What a path that is not a regular file is, in the words of a refusal.
std::string Kind(std::filesystem::file_type type)
{
  using std::filesystem::file_type;
  switch (type)
  {
    case file_type::directory:
      return "a folder";
    case file_type::fifo:
      return "a named pipe";
    case file_type::block:
    case file_type::character:
      return "a device";
    case file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}
} // namespace

void CheckRegularFile(const std::string& path, const std::string& role)
{
  const std::string what = role.empty() ? "" : " (" + role + ")";
  // status() follows links and never opens the file: opening a named pipe would block.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
  {
    throw Error(path + ": no such file" + what);
  }
  if (!std::filesystem::is_regular_file(status))
  {
    const std::string kind = Kind(status.type());
    throw Error(path + ": " + kind + (kind == "not a regular file" ? "" : ", not a regular file") +
                what);
  }
}

std::uint64_t FileSize(const std::string& path)
{
  CheckRegularFile(path);
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
  {
    throw Error(path + ": cannot tell the file's size (" + ec.message() + ")");
  }
  return size;
}

std::string ReadSmallFile(const std::string& path, std::uint64_t limit)
{
  const std::uint64_t size = FileSize(path);
  if (size > limit)
  {
    throw Error(path + ": the file holds " + std::to_string(size) + " bytes, more than the " +
                std::to_string(limit) + " expected of this kind of file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw Error(path + ": the file cannot be opened for reading (permissions?)");
  }
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size)
  {
    throw Error(path + ": reading the file failed");
  }
  return text;
}

std::uint64_t InflatedSize(const std::string& path,
                           std::uint64_t offset,
                           Wrapper wrapper,
                           std::uint64_t enough)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw Error(path + ": the file cannot be opened for reading (permissions?)");
  }
  in.seekg(static_cast<std::streamoff>(offset));
  z_stream z{};
  const int windowBits = wrapper == Wrapper::Gzip ? 15 + 16 : 15;
  if (inflateInit2(&z, windowBits) != Z_OK)
  {
    throw Error(path + ": zlib could not be initialised");
  }
  std::vector<unsigned char> input(1 << 16);
  std::vector<unsigned char> output(1 << 18);
  std::uint64_t total = 0;
  std::string failure;
  while (total < enough && failure.empty())
  {
    if (z.avail_in == 0)
    {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
      z.avail_in = static_cast<uInt>(in.gcount());
      z.next_in = input.data();
      if (z.avail_in == 0)
      {
        break; // the file ended: whatever was counted is what there is
      }
    }
    z.next_out = output.data();
    z.avail_out = static_cast<uInt>(output.size());
    const int status = inflate(&z, Z_NO_FLUSH);
    total += output.size() - z.avail_out;
    if (status == Z_STREAM_END)
    {
      // gzip allows members one after another; zlib streams end here.
      if (wrapper != Wrapper::Gzip || (z.avail_in == 0 && in.peek() == EOF))
      {
        break;
      }
      if (inflateReset(&z) != Z_OK)
      {
        failure = "inflateReset failed";
      }
    }
    else if (status != Z_OK && status != Z_BUF_ERROR)
    {
      failure = z.msg ? z.msg : "corrupt data";
    }
    else if (status == Z_BUF_ERROR && z.avail_in != 0)
    {
      failure = "corrupt data";
    }
  }
  inflateEnd(&z);
  if (!failure.empty())
  {
    throw Error(path + ": the compressed pixel data is corrupt (zlib: " + failure + ")");
  }
  return total;
}

void CheckComplete(const std::string& path,
                   const std::string& what,
                   std::uint64_t needed,
                   std::uint64_t available)
{
  if (available < needed)
  {
    throw Error(path + ": the file ends before its " + what + " does: " + std::to_string(needed) +
                " bytes are needed, " + std::to_string(available) +
                " are there (truncated or corrupt file?)");
  }
}

std::uint64_t Multiply(const std::string& path,
                       const std::string& what,
                       std::uint64_t a,
                       std::uint64_t b)
{
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
  {
    throw Error(path + ": " + what + " is too large (it overflows 64 bits)");
  }
  return a * b;
}

std::string Trim(const std::string& s)
{
  const auto a = s.find_first_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> Words(std::string_view text)
{
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size())
  {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])))
    {
      ++i;
    }
    const std::size_t start = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])))
    {
      ++i;
    }
    if (i > start)
    {
      words.emplace_back(text.substr(start, i - start));
    }
  }
  return words;
}

double Number(const std::string& path, const std::string& field, const std::string& word)
{
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(word.c_str(), &end);
  if (word.empty() || *end != '\0' || !std::isfinite(value) || errno == ERANGE)
  {
    throw Error(path + ": " + field + " holds \"" + word.substr(0, 40) +
                "\", which is not a finite number");
  }
  return value;
}

std::int64_t Integer(const std::string& path,
                     const std::string& field,
                     const std::string& word,
                     std::int64_t lo,
                     std::int64_t hi)
{
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(word.c_str(), &end, 10);
  if (word.empty() || *end != '\0' || errno == ERANGE || value < lo || value > hi)
  {
    throw Error(path + ": " + field + " holds \"" + word.substr(0, 40) +
                "\"; a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                " is needed");
  }
  return value;
}

std::string Lower(std::string text)
{
  std::transform(text.begin(),
                 text.end(),
                 text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         Lower(text.substr(text.size() - suffix.size())) == Lower(suffix);
}

} // namespace segrc::files
