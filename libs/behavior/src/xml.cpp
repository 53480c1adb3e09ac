#include "quadsag/behavior/xml.hpp"

#include <cstdint>
#include <stdexcept>

namespace quadsag::behavior {
namespace {

class XmlError : public std::runtime_error {
 public:
  XmlError(int line, const std::string& what) : std::runtime_error(what), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

bool IsNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
         static_cast<unsigned char>(c) >= 0x80;
}
bool IsNameChar(char c) {
  return IsNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
}
bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

void AppendUtf8(uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  std::unique_ptr<XmlElement> Document() {
    SkipMisc(/*allow_prolog=*/true);
    if (AtEnd()) throw XmlError(line_, "document has no root element");
    if (Peek() != '<') throw XmlError(line_, "text outside the root element");
    auto root = Element();
    SkipMisc(/*allow_prolog=*/false);
    if (!AtEnd()) throw XmlError(line_, "content after the root element");
    return root;
  }

 private:
  bool AtEnd() const { return pos_ >= s_.size(); }
  char Peek(std::size_t ahead = 0) const {
    return pos_ + ahead < s_.size() ? s_[pos_ + ahead] : '\0';
  }
  bool StartsWith(std::string_view p) const { return s_.substr(pos_, p.size()) == p; }
  void Advance(std::size_t n = 1) {
    for (std::size_t i = 0; i < n && pos_ < s_.size(); ++i) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(Peek())) Advance();
  }
  void Expect(char c, const std::string& context) {
    if (Peek() != c) {
      throw XmlError(line_, std::string("expected '") + c + "' " + context +
                                (AtEnd() ? " but the document ended" : ""));
    }
    Advance();
  }

  // Whitespace, comments and (once, at the start) the XML declaration.
  void SkipMisc(bool allow_prolog) {
    for (;;) {
      SkipSpace();
      if (StartsWith("<!--")) {
        Comment();
      } else if (StartsWith("<?")) {
        if (!allow_prolog || !StartsWith("<?xml")) {
          throw XmlError(line_, "processing instructions are not supported");
        }
        const int start = line_;
        const std::size_t end = s_.find("?>", pos_);
        if (end == std::string_view::npos) throw XmlError(start, "unterminated XML declaration");
        Advance(end + 2 - pos_);
        allow_prolog = false;
      } else if (StartsWith("<!")) {
        throw XmlError(line_, "DOCTYPE and CDATA are not supported");
      } else {
        return;
      }
    }
  }

  void Comment() {
    const int start = line_;
    Advance(4);
    const std::size_t end = s_.find("--", pos_);
    if (end == std::string_view::npos) throw XmlError(start, "unterminated comment");
    Advance(end - pos_);
    if (!StartsWith("-->")) throw XmlError(line_, "'--' is not allowed inside a comment");
    Advance(3);
  }

  std::string Name(const char* what) {
    if (!IsNameStart(Peek())) throw XmlError(line_, std::string("expected ") + what);
    const std::size_t start = pos_;
    while (!AtEnd() && IsNameChar(Peek())) Advance();
    return std::string(s_.substr(start, pos_ - start));
  }

  // Decodes an entity starting at '&' and appends it.
  void Entity(std::string* out) {
    const int start = line_;
    const std::size_t semi = s_.find(';', pos_);
    if (semi == std::string_view::npos || semi - pos_ > 12) {
      throw XmlError(start, "unterminated entity reference (a bare '&' must be written &amp;)");
    }
    const std::string_view name = s_.substr(pos_ + 1, semi - pos_ - 1);
    if (name == "lt") {
      out->push_back('<');
    } else if (name == "gt") {
      out->push_back('>');
    } else if (name == "amp") {
      out->push_back('&');
    } else if (name == "quot") {
      out->push_back('"');
    } else if (name == "apos") {
      out->push_back('\'');
    } else if (name.size() >= 2 && name[0] == '#') {
      uint32_t cp = 0;
      const bool hex = name[1] == 'x';
      const std::string_view digits = name.substr(hex ? 2 : 1);
      if (digits.empty()) throw XmlError(start, "empty character reference");
      for (char c : digits) {
        int d = -1;
        if (c >= '0' && c <= '9') d = c - '0';
        if (hex && c >= 'a' && c <= 'f') d = c - 'a' + 10;
        if (hex && c >= 'A' && c <= 'F') d = c - 'A' + 10;
        if (d < 0) throw XmlError(start, "bad character reference '&" + std::string(name) + ";'");
        cp = cp * (hex ? 16 : 10) + static_cast<uint32_t>(d);
        if (cp > 0x10FFFF) throw XmlError(start, "character reference out of range");
      }
      if (cp == 0) throw XmlError(start, "character reference to NUL");
      AppendUtf8(cp, out);
    } else {
      throw XmlError(start, "unknown entity '&" + std::string(name) + ";'");
    }
    Advance(semi + 1 - pos_);
  }

  std::string AttributeValue() {
    const char quote = Peek();
    if (quote != '"' && quote != '\'') throw XmlError(line_, "attribute value must be quoted");
    const int start = line_;
    Advance();
    std::string value;
    for (;;) {
      if (AtEnd()) throw XmlError(start, "unterminated attribute value");
      const char c = Peek();
      if (c == quote) break;
      if (c == '<') throw XmlError(line_, "'<' is not allowed in an attribute value");
      if (c == '&') {
        Entity(&value);
      } else {
        value.push_back(c);
        Advance();
      }
    }
    Advance();
    return value;
  }

  std::unique_ptr<XmlElement> Element() {
    // Bounded nesting so a hostile file cannot exhaust the stack.
    if (++depth_ > kMaxDepth) throw XmlError(line_, "elements nested deeper than 256 levels");
    auto el = std::make_unique<XmlElement>();
    el->line = line_;
    Expect('<', "to open an element");
    el->name = Name("an element name after '<'");
    for (;;) {
      const bool had_space = !AtEnd() && IsSpace(Peek());
      SkipSpace();
      if (AtEnd()) throw XmlError(el->line, "unterminated tag <" + el->name + ">");
      if (Peek() == '/') {
        Advance();
        Expect('>', "after '/' in a self-closing tag");
        --depth_;
        return el;
      }
      if (Peek() == '>') {
        Advance();
        break;
      }
      if (!had_space) throw XmlError(line_, "expected whitespace between attributes");
      XmlAttribute attr;
      attr.line = line_;
      attr.name = Name("an attribute name");
      SkipSpace();
      Expect('=', "after attribute name '" + attr.name + "'");
      SkipSpace();
      attr.value = AttributeValue();
      if (el->FindAttribute(attr.name) != nullptr) {
        throw XmlError(attr.line, "duplicate attribute '" + attr.name + "' in <" + el->name + ">");
      }
      el->attributes.push_back(std::move(attr));
    }
    // Content.
    for (;;) {
      if (AtEnd()) throw XmlError(el->line, "element <" + el->name + "> is never closed");
      if (StartsWith("</")) {
        Advance(2);
        const int close_line = line_;
        const std::string close = Name("an element name after '</'");
        if (close != el->name) {
          throw XmlError(close_line, "closing tag </" + close + "> does not match <" + el->name +
                                         "> opened on line " + std::to_string(el->line));
        }
        SkipSpace();
        Expect('>', "to end the closing tag");
        break;
      }
      if (StartsWith("<!--")) {
        Comment();
      } else if (StartsWith("<!") || StartsWith("<?")) {
        throw XmlError(line_, "CDATA, DOCTYPE and processing instructions are not supported");
      } else if (Peek() == '<') {
        el->children.push_back(Element());
      } else if (Peek() == '&') {
        Entity(&el->text);
      } else {
        el->text.push_back(Peek());
        Advance();
      }
    }
    // Trim character data.
    const std::size_t b = el->text.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) {
      el->text.clear();
    } else {
      el->text = el->text.substr(b, el->text.find_last_not_of(" \t\r\n") - b + 1);
    }
    --depth_;
    return el;
  }

  std::string_view s_;
  static constexpr int kMaxDepth = 256;
  std::size_t pos_ = 0;
  int line_ = 1;
  int depth_ = 0;
};

}  // namespace

const XmlAttribute* XmlElement::FindAttribute(std::string_view attr_name) const {
  for (const auto& a : attributes)
    if (a.name == attr_name) return &a;
  return nullptr;
}

std::unique_ptr<XmlElement> ParseXml(std::string_view text, const std::string& source,
                                     std::string* error) {
  try {
    Parser parser(text);
    return parser.Document();
  } catch (const XmlError& e) {
    if (error) *error = source + ":" + std::to_string(e.line()) + ": " + e.what();
    return nullptr;
  }
}

}  // namespace quadsag::behavior
