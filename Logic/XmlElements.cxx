#include "XmlElements.h"

#include <cctype>

#include "Error.h"

namespace segrc
{

namespace
{
constexpr std::size_t kMaxElements = 100000;

} // namespace

std::vector<XmlElement> ScanXml(const std::string& path, const std::string& text, std::size_t end)
{
  std::vector<XmlElement> elements;
  std::vector<int> open;
  std::size_t at = 0;
  auto fail = [&](const std::string& what)
  { throw Error(path + ": the XML is damaged near byte " + std::to_string(at) + ": " + what); };
  while ((at = text.find('<', at)) != std::string::npos && at < end)
  {
    if (text.compare(at, 2, "<?") == 0 || text.compare(at, 4, "<!--") == 0)
    {
      const auto close = text.find(text[at + 1] == '?' ? "?>" : "-->", at);
      if (close == std::string::npos)
      {
        fail("an unclosed comment or declaration");
      }
      at = close + 2;
      continue;
    }
    if (text.compare(at, 2, "</") == 0)
    {
      const auto close = text.find('>', at);
      if (close == std::string::npos || open.empty())
      {
        fail("a closing tag without an opening one");
      }
      std::string name = text.substr(at + 2, close - at - 2);
      name.erase(name.find_last_not_of(" \t\r\n") + 1);
      if (name != elements[static_cast<std::size_t>(open.back())].name)
      {
        fail("</" + name.substr(0, 40) + "> closes <" +
             elements[static_cast<std::size_t>(open.back())].name + ">");
      }
      XmlElement& closed = elements[static_cast<std::size_t>(open.back())];
      closed.contentEnd = closed.contentEnd == std::string::npos ? at : closed.contentEnd;
      open.pop_back();
      at = close + 1;
      continue;
    }
    if (elements.size() >= kMaxElements)
    {
      fail("more than " + std::to_string(kMaxElements) + " elements");
    }
    XmlElement e;
    e.parent = open.empty() ? -1 : open.back();
    if (e.parent >= 0)
    {
      // Text after a child (VTK's <InformationKey> inside a DataArray) is not the array's.
      XmlElement& parent = elements[static_cast<std::size_t>(e.parent)];
      parent.contentEnd = parent.contentEnd == std::string::npos ? at : parent.contentEnd;
    }
    std::size_t i = at + 1;
    while (i < end && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_'))
    {
      e.name += text[i++];
    }
    if (e.name.empty())
    {
      fail("a tag without a name");
    }
    bool selfClosing = false;
    for (;;)
    {
      while (i < end && std::isspace(static_cast<unsigned char>(text[i])))
      {
        ++i;
      }
      if (i >= end)
      {
        fail("an unfinished <" + e.name + "> tag");
      }
      if (text[i] == '>' || text.compare(i, 2, "/>") == 0)
      {
        selfClosing = text[i] == '/';
        i += selfClosing ? 2 : 1;
        break;
      }
      const std::size_t nameStart = i;
      while (i < end && text[i] != '=' && !std::isspace(static_cast<unsigned char>(text[i])) &&
             text[i] != '>')
      {
        ++i;
      }
      const std::string key = text.substr(nameStart, i - nameStart);
      while (i < end && std::isspace(static_cast<unsigned char>(text[i])))
      {
        ++i;
      }
      if (i + 1 >= end || text[i] != '=')
      {
        fail("attribute " + key.substr(0, 40) + " of <" + e.name + "> has no value");
      }
      ++i;
      while (i < end && std::isspace(static_cast<unsigned char>(text[i])))
      {
        ++i;
      }
      const char quote = i < end ? text[i] : '\0';
      const auto close =
        (quote == '"' || quote == '\'') ? text.find(quote, i + 1) : std::string::npos;
      if (close == std::string::npos || close >= end)
      {
        fail("attribute " + key.substr(0, 40) + " of <" + e.name + "> is not quoted");
      }
      e.attributes[key] = text.substr(i + 1, close - i - 1);
      i = close + 1;
    }
    e.contentBegin = i;
    e.contentEnd = selfClosing ? i : std::string::npos;
    elements.push_back(std::move(e));
    if (!selfClosing)
    {
      open.push_back(static_cast<int>(elements.size() - 1));
    }
    at = i;
  }
  // With appended data the scan stops inside <VTKFile>, before <AppendedData>.
  if (!open.empty() && !(end < text.size() && open.size() == 1))
  {
    throw Error(path + ": the XML ends inside <" +
                elements[static_cast<std::size_t>(open.back())].name + "> (truncated file?)");
  }
  for (const int e : open)
  {
    elements[static_cast<std::size_t>(e)].contentEnd = end;
  }
  return elements;
}

} // namespace segrc
