#include "quadsag/lcmreflect/parser.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <string>

namespace quadsag::lcmreflect {

ParseError::ParseError(std::string source, int line, const std::string& message)
    : std::runtime_error(source + ":" + std::to_string(line) + ": " + message),
      source_(std::move(source)),
      line_(line),
      message_(message) {}

const char* ScalarKindName(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::kInt8:
      return "int8_t";
    case ScalarKind::kInt16:
      return "int16_t";
    case ScalarKind::kInt32:
      return "int32_t";
    case ScalarKind::kInt64:
      return "int64_t";
    case ScalarKind::kFloat:
      return "float";
    case ScalarKind::kDouble:
      return "double";
    case ScalarKind::kBoolean:
      return "boolean";
    case ScalarKind::kByte:
      return "byte";
    case ScalarKind::kString:
      return "string";
    case ScalarKind::kStruct:
      return "";
  }
  return "";
}

bool IsIntegerKind(ScalarKind kind) {
  return kind == ScalarKind::kInt8 || kind == ScalarKind::kInt16 || kind == ScalarKind::kInt32 ||
         kind == ScalarKind::kInt64;
}

size_t PrimitiveWireBytes(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::kInt8:
    case ScalarKind::kBoolean:
    case ScalarKind::kByte:
      return 1;
    case ScalarKind::kInt16:
      return 2;
    case ScalarKind::kInt32:
    case ScalarKind::kFloat:
      return 4;
    case ScalarKind::kInt64:
    case ScalarKind::kDouble:
      return 8;
    case ScalarKind::kString:
    case ScalarKind::kStruct:
      return 0;
  }
  return 0;
}

namespace {

const std::map<std::string, ScalarKind, std::less<>>& PrimitiveNames() {
  static const std::map<std::string, ScalarKind, std::less<>> names = {
      {"int8_t", ScalarKind::kInt8},     {"int16_t", ScalarKind::kInt16},
      {"int32_t", ScalarKind::kInt32},   {"int64_t", ScalarKind::kInt64},
      {"float", ScalarKind::kFloat},     {"double", ScalarKind::kDouble},
      {"boolean", ScalarKind::kBoolean}, {"byte", ScalarKind::kByte},
      {"string", ScalarKind::kString}};
  return names;
}

bool IsKeyword(std::string_view word) {
  return word == "struct" || word == "package" || word == "const" || word == "enum" ||
         PrimitiveNames().count(word) > 0;
}

enum class TokenKind { kWord, kNumber, kPunct, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;
  int line = 0;
};

std::string Describe(const Token& token) {
  if (token.kind == TokenKind::kEnd) return "end of file";
  return "'" + token.text + "'";
}

// Splits .lcm text into words (identifiers, possibly dotted), numbers and punctuation.
class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  std::vector<Token> Tokenize() {
    std::vector<Token> tokens;
    while (true) {
      SkipSpaceAndComments();
      Token token;
      token.line = line_;
      if (pos_ >= text_.size()) {
        tokens.push_back(token);
        return tokens;
      }
      const char c = text_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        token.kind = TokenKind::kWord;
        while (pos_ < text_.size() && IsWordChar(text_[pos_])) token.text += text_[pos_++];
      } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.' ||
                 ((c == '-' || c == '+') && pos_ + 1 < text_.size() &&
                  (std::isdigit(static_cast<unsigned char>(text_[pos_ + 1])) ||
                   text_[pos_ + 1] == '.'))) {
        token.kind = TokenKind::kNumber;
        token.text += text_[pos_++];
        while (pos_ < text_.size()) {
          const char n = text_[pos_];
          const char prev = token.text.back();
          const bool exponent_sign =
              (n == '-' || n == '+') && (prev == 'e' || prev == 'E') && !IsHex(token.text);
          if (!std::isalnum(static_cast<unsigned char>(n)) && n != '.' && n != '_' &&
              !exponent_sign) {
            break;
          }
          token.text += n;
          ++pos_;
        }
      } else if (c == '{' || c == '}' || c == '[' || c == ']' || c == ';' || c == ',' || c == '=') {
        token.kind = TokenKind::kPunct;
        token.text = std::string(1, c);
        ++pos_;
      } else {
        const bool printable = std::isprint(static_cast<unsigned char>(c));
        throw ParseError(source_, line_,
                         printable
                             ? std::string("unexpected character '") + c + "'"
                             : "unexpected byte " + std::to_string(static_cast<unsigned char>(c)));
      }
      tokens.push_back(std::move(token));
    }
  }

 private:
  static bool IsWordChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
  }
  static bool IsHex(const std::string& text) {
    const size_t start = (text[0] == '-' || text[0] == '+') ? 1 : 0;
    return text.size() > start + 1 && text[start] == '0' &&
           (text[start + 1] == 'x' || text[start + 1] == 'X');
  }

  void SkipSpaceAndComments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (text_.compare(pos_, 2, "//") == 0) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (text_.compare(pos_, 2, "/*") == 0) {
        const int start_line = line_;
        pos_ += 2;
        while (pos_ < text_.size() && text_.compare(pos_, 2, "*/") != 0) {
          if (text_[pos_] == '\n') ++line_;
          ++pos_;
        }
        if (pos_ >= text_.size()) {
          throw ParseError(source_, start_line, "unterminated /* comment");
        }
        pos_ += 2;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
};

bool IsIdentifier(const std::string& text) {
  if (text.empty() || std::isdigit(static_cast<unsigned char>(text[0]))) return false;
  for (char c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

bool IsQualifiedName(const std::string& text) {
  size_t start = 0;
  while (true) {
    const size_t dot = text.find('.', start);
    if (!IsIdentifier(text.substr(start, dot == std::string::npos ? dot : dot - start))) {
      return false;
    }
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, const std::string& source)
      : tokens_(std::move(tokens)), source_(source) {}

  std::vector<StructDef> ParseFile() {
    std::vector<StructDef> structs;
    if (Peek().kind == TokenKind::kWord && Peek().text == "package") {
      Next();
      const Token name = Next();
      if (name.kind != TokenKind::kWord || !IsQualifiedName(name.text)) {
        Fail(name, "expected a package name after 'package', got " + Describe(name));
      }
      package_ = name.text;
      Expect(";", "after the package name");
    }
    while (Peek().kind != TokenKind::kEnd) {
      const Token& token = Peek();
      if (token.kind == TokenKind::kWord && token.text == "package") {
        Fail(token, "'package' must come first and only once");
      }
      if (token.kind == TokenKind::kWord && token.text == "enum") {
        Fail(token, "'enum' is not supported (use const members)");
      }
      if (token.kind != TokenKind::kWord || token.text != "struct") {
        Fail(token, "expected 'struct', got " + Describe(token));
      }
      structs.push_back(ParseStruct());
    }
    return structs;
  }

 private:
  const Token& Peek() const { return tokens_[index_]; }
  Token Next() {
    Token token = tokens_[index_];
    if (index_ + 1 < tokens_.size()) ++index_;
    return token;
  }
  bool Accept(const char* punct) {
    if (Peek().kind == TokenKind::kPunct && Peek().text == punct) {
      Next();
      return true;
    }
    return false;
  }
  void Expect(const char* punct, const std::string& where) {
    const Token token = Next();
    if (token.kind != TokenKind::kPunct || token.text != punct) {
      Fail(token, std::string("expected '") + punct + "' " + where + ", got " + Describe(token));
    }
  }
  [[noreturn]] void Fail(const Token& token, const std::string& message) const {
    throw ParseError(source_, token.line, message);
  }

  std::string Qualify(const std::string& name) const {
    if (name.find('.') != std::string::npos || package_.empty()) return name;
    return package_ + "." + name;
  }

  StructDef ParseStruct() {
    StructDef def;
    def.line = Next().line;  // 'struct'
    def.source = source_;
    const Token name = Next();
    if (name.kind != TokenKind::kWord || !IsQualifiedName(name.text) || IsKeyword(name.text)) {
      Fail(name, "expected a struct name after 'struct', got " + Describe(name));
    }
    def.full_name = Qualify(name.text);
    const size_t dot = def.full_name.rfind('.');
    def.package = dot == std::string::npos ? "" : def.full_name.substr(0, dot);
    def.name = dot == std::string::npos ? def.full_name : def.full_name.substr(dot + 1);
    Expect("{", "after 'struct " + name.text + "'");
    names_.clear();
    while (!Accept("}")) {
      const Token& token = Peek();
      if (token.kind == TokenKind::kEnd) {
        Fail(token, "struct '" + def.name + "' is missing its closing '}'");
      }
      if (token.kind == TokenKind::kWord && token.text == "const") {
        ParseConstants(def);
      } else {
        ParseMembers(def);
      }
    }
    Accept(";");  // tolerated after the closing brace
    return def;
  }

  void CheckNewName(const Token& token, const StructDef& def) {
    if (!IsIdentifier(token.text) || IsKeyword(token.text)) {
      Fail(token, "expected a field name, got " + Describe(token));
    }
    if (!names_.insert(token.text).second) {
      Fail(token, "duplicate field name '" + token.text + "' in struct '" + def.name + "'");
    }
  }

  TypeRef ParseType() {
    const Token token = Next();
    if (token.kind != TokenKind::kWord) Fail(token, "expected a type, got " + Describe(token));
    if (token.text == "struct" || token.text == "package" || token.text == "enum") {
      Fail(token, "expected a type, got " + Describe(token) + " (missing '}'?)");
    }
    TypeRef type;
    const auto primitive = PrimitiveNames().find(token.text);
    if (primitive != PrimitiveNames().end()) {
      type.kind = primitive->second;
    } else {
      if (!IsQualifiedName(token.text)) Fail(token, "bad type name '" + token.text + "'");
      type.kind = ScalarKind::kStruct;
      type.struct_name = Qualify(token.text);
    }
    return type;
  }

  void ParseMembers(StructDef& def) {
    const TypeRef type = ParseType();
    do {
      const Token name = Next();
      CheckNewName(name, def);
      Member member;
      member.name = name.text;
      member.type = type;
      member.line = name.line;
      while (Accept("[")) member.dimensions.push_back(ParseDimension(def, member));
      def.members.push_back(std::move(member));
    } while (Accept(","));
    Expect(";", "after member '" + def.members.back().name + "'");
  }

  Dimension ParseDimension(const StructDef& def, const Member& member) {
    const Token size = Next();
    Dimension dim;
    dim.size_text = size.text;
    if (size.kind == TokenKind::kNumber) {
      char* end = nullptr;
      errno = 0;
      const long long value = std::strtoll(size.text.c_str(), &end, 10);
      if (*end != '\0' || errno != 0 || value < 0 || value > std::numeric_limits<int32_t>::max()) {
        Fail(size, "array size of '" + member.name + "' must be a decimal integer in [0, 2^31), " +
                       "got '" + size.text + "'");
      }
      dim.fixed_size = value;
    } else if (size.kind == TokenKind::kWord) {
      dim.is_variable = true;
      const Member* sizer = nullptr;
      for (const Member& m : def.members) {
        if (m.name == size.text) sizer = &m;
      }
      if (sizer == nullptr) {
        for (const Constant& c : def.constants) {
          if (c.name == size.text) {
            Fail(size, "array size '" + size.text + "' of '" + member.name +
                           "' is a constant; lcm-gen sizes arrays by number or by member");
          }
        }
        Fail(size, "array size '" + size.text + "' of '" + member.name +
                       "' is not a member declared before it in struct '" + def.name + "'");
      }
      if (!IsIntegerKind(sizer->type.kind) || !sizer->dimensions.empty()) {
        Fail(size, "array size '" + size.text + "' of '" + member.name +
                       "' must be a scalar int8_t/int16_t/int32_t/int64_t member");
      }
    } else {
      Fail(size, "expected an array size after '[', got " + Describe(size));
    }
    Expect("]", "after the array size of '" + member.name + "'");
    return dim;
  }

  void ParseConstants(StructDef& def) {
    Next();  // 'const'
    const Token type_token = Peek();
    const TypeRef type = ParseType();
    if (!IsIntegerKind(type.kind) && type.kind != ScalarKind::kFloat &&
        type.kind != ScalarKind::kDouble) {
      Fail(type_token,
           "constants must be int8_t, int16_t, int32_t, int64_t, float or double, "
           "got " +
               Describe(type_token));
    }
    do {
      const Token name = Next();
      CheckNewName(name, def);
      Expect("=", "after constant '" + name.text + "'");
      const Token value = Next();
      if (value.kind != TokenKind::kNumber) {
        Fail(value, "expected a number for constant '" + name.text + "', got " + Describe(value));
      }
      CheckConstantValue(type.kind, name.text, value);
      def.constants.push_back(Constant{name.text, type.kind, value.text, name.line});
    } while (Accept(","));
    Expect(";", "after constant '" + def.constants.back().name + "'");
  }

  void CheckConstantValue(ScalarKind kind, const std::string& name, const Token& value) const {
    char* end = nullptr;
    errno = 0;
    if (IsIntegerKind(kind)) {
      const long long v = std::strtoll(value.text.c_str(), &end, 0);
      int bits = 64;
      if (kind == ScalarKind::kInt8) bits = 8;
      if (kind == ScalarKind::kInt16) bits = 16;
      if (kind == ScalarKind::kInt32) bits = 32;
      const long long max =
          bits == 64 ? std::numeric_limits<long long>::max() : (1LL << (bits - 1)) - 1;
      const long long min = bits == 64 ? std::numeric_limits<long long>::min() : -max - 1;
      if (*end != '\0' || errno != 0 || v < min || v > max) {
        Fail(value, "value '" + value.text + "' of constant '" + name + "' is not a valid " +
                        ScalarKindName(kind));
      }
    } else {
      std::strtod(value.text.c_str(), &end);
      if (*end != '\0' || end == value.text.c_str()) {
        Fail(value, "value '" + value.text + "' of constant '" + name + "' is not a number");
      }
    }
  }

  std::vector<Token> tokens_;
  size_t index_ = 0;
  const std::string& source_;
  std::string package_;
  std::set<std::string> names_;
};

}  // namespace

std::vector<StructDef> ParseLcm(std::string_view text, const std::string& source) {
  Lexer lexer(text, source);
  Parser parser(lexer.Tokenize(), source);
  return parser.ParseFile();
}

}  // namespace quadsag::lcmreflect
