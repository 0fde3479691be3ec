#include "PrintableText.h"

#include <cstdint>

namespace segrc
{

namespace
{
const char kHex[] = "0123456789abcdef";

void AppendHex(std::string& out, const char* prefix, unsigned value, int digits)
{
  out += prefix;
  for (int d = digits - 1; d >= 0; --d)
  {
    out += kHex[(value >> (4 * d)) & 0xf];
  }
}

// The length of the valid UTF-8 sequence at text[at] (2 to 4 bytes), and its code point; 0 when
// the bytes there are not one (a stray continuation byte, an overlong form, a surrogate).
std::size_t Utf8Sequence(std::string_view text, std::size_t at, std::uint32_t& code)
{
  const auto lead = static_cast<unsigned char>(text[at]);
  const std::size_t length = lead >= 0xf0 && lead <= 0xf4 ? 4
                             : lead >= 0xe0               ? 3
                             : lead >= 0xc2               ? 2
                                                          : 0;
  if (length == 0 || lead >= 0xf5 || at + length > text.size())
  {
    return 0;
  }
  code = lead & (0x7f >> length);
  for (std::size_t k = 1; k < length; ++k)
  {
    const auto next = static_cast<unsigned char>(text[at + k]);
    if ((next & 0xc0) != 0x80)
    {
      return 0;
    }
    code = (code << 6) | (next & 0x3f);
  }
  const std::uint32_t least[] = { 0, 0, 0x80, 0x800, 0x10000 };
  if (code < least[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff))
  {
    return 0;
  }
  return length;
}
} // namespace

std::string PrintableText(std::string_view text)
{
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();)
  {
    const auto c = static_cast<unsigned char>(text[at]);
    if (c >= 0x20 && c < 0x7f)
    {
      out += static_cast<char>(c);
      ++at;
      continue;
    }
    std::uint32_t code = 0;
    const std::size_t length = c >= 0x80 ? Utf8Sequence(text, at, code) : 0;
    if (length > 0 && code >= 0xa0)
    {
      out.append(text.substr(at, length));
    }
    else if (length > 0)
    {
      AppendHex(out, "\\u", code, 4); // a C1 control: CSI (U+009B) starts escape sequences too
    }
    else if (c == '\n' || c == '\r' || c == '\t')
    {
      out += c == '\n' ? "\\n" : c == '\r' ? "\\r" : "\\t";
    }
    else
    {
      AppendHex(out, "\\x", c, 2);
    }
    at += length > 0 ? length : 1;
  }
  return out;
}

} // namespace segrc
