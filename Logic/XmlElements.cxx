#include "XmlElements.h"

#include <cctype>

#include "Error.h"

namespace segrc
{

namespace
{
constexpr std::size_t kMaxElements = 100000;

// One pass over text[0, end): each tag in turn, the open elements on a stack.
class XmlScanner
{
public:
  XmlScanner(const std::string& path, const std::string& text, std::size_t end)
    : path_(path)
    , text_(text)
    , end_(end)
  {
  }

  std::vector<XmlElement> Scan()
  {
    while ((at_ = text_.find('<', at_)) != std::string::npos && at_ < end_)
    {
      if (text_.compare(at_, 2, "<?") == 0 || text_.compare(at_, 4, "<!--") == 0)
      {
        SkipDeclarationOrComment();
      }
      else if (text_.compare(at_, 2, "</") == 0)
      {
        CloseElement();
      }
      else
      {
        OpenElement();
      }
    }
    return Finish();
  }

private:
  // Messages name the byte where the tag being read starts.
  [[noreturn]] void Fail(const std::string& what) const
  {
    throw Error(path_ + ": the XML is damaged near byte " + std::to_string(at_) + ": " + what);
  }

  XmlElement& Open() { return elements_[static_cast<std::size_t>(open_.back())]; }

  void SkipSpace(std::size_t& i) const
  {
    while (i < end_ && std::isspace(static_cast<unsigned char>(text_[i])))
    {
      ++i;
    }
  }

  void SkipDeclarationOrComment()
  {
    const auto close = text_.find(text_[at_ + 1] == '?' ? "?>" : "-->", at_);
    if (close == std::string::npos)
    {
      Fail("an unclosed comment or declaration");
    }
    at_ = close + 2;
  }

  void CloseElement()
  {
    const auto close = text_.find('>', at_);
    if (close == std::string::npos || open_.empty())
    {
      Fail("a closing tag without an opening one");
    }
    std::string name = text_.substr(at_ + 2, close - at_ - 2);
    name.erase(name.find_last_not_of(" \t\r\n") + 1);
    if (name != Open().name)
    {
      Fail("</" + name.substr(0, 40) + "> closes <" + Open().name + ">");
    }
    XmlElement& closed = Open();
    closed.contentEnd = closed.contentEnd == std::string::npos ? at_ : closed.contentEnd;
    open_.pop_back();
    at_ = close + 1;
  }

  void OpenElement()
  {
    if (elements_.size() >= kMaxElements)
    {
      Fail("more than " + std::to_string(kMaxElements) + " elements");
    }
    XmlElement e;
    e.parent = open_.empty() ? -1 : open_.back();
    if (e.parent >= 0)
    {
      // Text after a child (VTK's <InformationKey> inside a DataArray) is not the array's.
      XmlElement& parent = Open();
      parent.contentEnd = parent.contentEnd == std::string::npos ? at_ : parent.contentEnd;
    }
    std::size_t i = at_ + 1;
    while (i < end_ && (std::isalnum(static_cast<unsigned char>(text_[i])) || text_[i] == '_'))
    {
      e.name += text_[i++];
    }
    if (e.name.empty())
    {
      Fail("a tag without a name");
    }
    const bool selfClosing = ReadAttributes(e, i);
    e.contentBegin = i;
    e.contentEnd = selfClosing ? i : std::string::npos;
    elements_.push_back(std::move(e));
    if (!selfClosing)
    {
      open_.push_back(static_cast<int>(elements_.size() - 1));
    }
    at_ = i;
  }

  // The attributes from `i` up to the end of the tag (`i` then just after it); true for "/>".
  bool ReadAttributes(XmlElement& e, std::size_t& i)
  {
    for (;;)
    {
      SkipSpace(i);
      if (i >= end_)
      {
        Fail("an unfinished <" + e.name + "> tag");
      }
      if (text_[i] == '>' || text_.compare(i, 2, "/>") == 0)
      {
        const bool selfClosing = text_[i] == '/';
        i += selfClosing ? 2 : 1;
        return selfClosing;
      }
      ReadAttribute(e, i);
    }
  }

  // key="value" or key='value' from `i` (`i` then just after it).
  void ReadAttribute(XmlElement& e, std::size_t& i)
  {
    const std::size_t nameStart = i;
    while (i < end_ && text_[i] != '=' && !std::isspace(static_cast<unsigned char>(text_[i])) &&
           text_[i] != '>')
    {
      ++i;
    }
    const std::string key = text_.substr(nameStart, i - nameStart);
    SkipSpace(i);
    if (i + 1 >= end_ || text_[i] != '=')
    {
      Fail("attribute " + key.substr(0, 40) + " of <" + e.name + "> has no value");
    }
    ++i;
    SkipSpace(i);
    const char quote = i < end_ ? text_[i] : '\0';
    const auto close =
      (quote == '"' || quote == '\'') ? text_.find(quote, i + 1) : std::string::npos;
    if (close == std::string::npos || close >= end_)
    {
      Fail("attribute " + key.substr(0, 40) + " of <" + e.name + "> is not quoted");
    }
    e.attributes[key] = text_.substr(i + 1, close - i - 1);
    i = close + 1;
  }

  std::vector<XmlElement> Finish()
  {
    // With appended data the scan stops inside <VTKFile>, before <AppendedData>.
    if (!open_.empty() && !(end_ < text_.size() && open_.size() == 1))
    {
      throw Error(path_ + ": the XML ends inside <" + Open().name + "> (truncated file?)");
    }
    for (const int e : open_)
    {
      elements_[static_cast<std::size_t>(e)].contentEnd = end_;
    }
    return std::move(elements_);
  }

  const std::string& path_;
  const std::string& text_;
  std::size_t end_;
  std::size_t at_ = 0;
  std::vector<XmlElement> elements_;
  std::vector<int> open_;
};

} // namespace

std::vector<XmlElement> ScanXml(const std::string& path, const std::string& text, std::size_t end)
{
  return XmlScanner(path, text, end).Scan();
}

} // namespace segrc
