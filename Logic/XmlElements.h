#pragma once
// Private to Logic: the elements of an XML document's head, as the .vtp parser needs them: names,
// attributes, parents and the range of each element's own text. Not a general XML parser (no
// entities, no CDATA): enough for what VTK writes, and strict about everything else.

#include <map>
#include <string>
#include <vector>

namespace segrc
{

struct XmlElement
{
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t contentBegin = 0;
  std::size_t contentEnd = 0; ///< the element's own text: up to its first child or its end tag
  int parent = -1;
};

/// The elements of text[0, end). With `end` before the end of the text (where VTK's appended
/// data starts), the outermost element may stay open. Throws segrc::Error naming `path`.
std::vector<XmlElement> ScanXml(const std::string& path, const std::string& text, std::size_t end);

} // namespace segrc
