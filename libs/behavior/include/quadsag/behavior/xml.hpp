#pragma once
// A small strict XML parser for behavior-tree files: elements, attributes, comments,
// self-closing tags, the five predefined entities and numeric character references, an
// optional <?xml ...?> prolog. No DTDs, no CDATA, no namespaces. Errors carry the line number.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace quadsag::behavior {

struct XmlAttribute {
  std::string name;
  std::string value;
  int line = 0;
};

struct XmlElement {
  std::string name;
  std::vector<XmlAttribute> attributes;  // in document order, names unique
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  // concatenated character data directly inside this element, trimmed
  int line = 0;

  const XmlAttribute* FindAttribute(std::string_view attr_name) const;
};

// Parses a whole document into its root element. On failure returns null and sets *error to
// "<source>:<line>: <what>".
std::unique_ptr<XmlElement> ParseXml(std::string_view text, const std::string& source,
                                     std::string* error);

}  // namespace quadsag::behavior
