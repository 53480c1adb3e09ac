#include "quadsag/lcmreflect/parser.hpp"

#include <gtest/gtest.h>

#include <string>

#include "quadsag/lcmreflect/type_registry.hpp"

namespace quadsag::lcmreflect {
namespace {

TEST(ParserTest, ParsesPackageStructMembersAndComments) {
  const std::vector<StructDef> structs = ParseLcm(R"(
    // line comment
    package demo;
    /* block
       comment */ struct point_t {
      double xyz[3];   // fixed array
      int32_t n;
      byte data[n];
      string name, alias;
      float grid[2][n];
      other_t child;
      pkg.qualified_t q;
    }
    struct other_t { int8_t x; }
  )",
                                                  "demo.lcm");
  ASSERT_EQ(structs.size(), 2u);
  const StructDef& point = structs[0];
  EXPECT_EQ(point.package, "demo");
  EXPECT_EQ(point.name, "point_t");
  EXPECT_EQ(point.full_name, "demo.point_t");
  EXPECT_EQ(point.line, 5);
  ASSERT_EQ(point.members.size(), 8u);
  EXPECT_EQ(point.members[0].name, "xyz");
  EXPECT_EQ(point.members[0].type.kind, ScalarKind::kDouble);
  ASSERT_EQ(point.members[0].dimensions.size(), 1u);
  EXPECT_FALSE(point.members[0].dimensions[0].is_variable);
  EXPECT_EQ(point.members[0].dimensions[0].fixed_size, 3);
  EXPECT_EQ(point.members[2].name, "data");
  EXPECT_TRUE(point.members[2].dimensions[0].is_variable);
  EXPECT_EQ(point.members[2].dimensions[0].size_text, "n");
  EXPECT_EQ(point.members[2].line, 8);
  EXPECT_EQ(point.members[3].name, "name");
  EXPECT_EQ(point.members[4].name, "alias");
  EXPECT_EQ(point.members[4].type.kind, ScalarKind::kString);
  ASSERT_EQ(point.members[5].dimensions.size(), 2u);
  EXPECT_EQ(point.members[5].dimensions[0].fixed_size, 2);
  EXPECT_TRUE(point.members[5].dimensions[1].is_variable);
  EXPECT_EQ(point.members[6].type.kind, ScalarKind::kStruct);
  EXPECT_EQ(point.members[6].type.struct_name, "demo.other_t");
  EXPECT_EQ(point.members[7].type.struct_name, "pkg.qualified_t");
  EXPECT_EQ(structs[1].full_name, "demo.other_t");
}

TEST(ParserTest, ParsesConstants) {
  const auto structs = ParseLcm(R"(struct c_t {
    const int8_t LOW = -128, HIGH = 127;
    const int64_t MASK = 0x7fffffffffffffff;
    const double PI = 3.14159, TINY = 1e-9;
    const float HALF = .5;
    int32_t x;
  })",
                                "c.lcm");
  ASSERT_EQ(structs.size(), 1u);
  EXPECT_EQ(structs[0].package, "");
  EXPECT_EQ(structs[0].full_name, "c_t");
  ASSERT_EQ(structs[0].constants.size(), 6u);
  EXPECT_EQ(structs[0].constants[0].name, "LOW");
  EXPECT_EQ(structs[0].constants[0].value_text, "-128");
  EXPECT_EQ(structs[0].constants[4].value_text, "1e-9");
  EXPECT_EQ(structs[0].constants[5].kind, ScalarKind::kFloat);
  ASSERT_EQ(structs[0].members.size(), 1u);
}

// The error names the source and the line of the offending token, and says what is wrong.
void ExpectParseError(const std::string& text, int line, const std::string& fragment) {
  try {
    ParseLcm(text, "bad.lcm");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ParseError& error) {
    EXPECT_EQ(error.source(), "bad.lcm");
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_NE(error.message().find(fragment), std::string::npos)
        << "'" << error.what() << "' lacks '" << fragment << "'";
    EXPECT_EQ(std::string(error.what()).rfind("bad.lcm:" + std::to_string(line) + ": ", 0), 0u)
        << error.what();
  }
}

TEST(ParserTest, MalformedTextGivesLineNumbers) {
  ExpectParseError("struct a_t {\n  int32_t x\n}\n", 3, "expected ';' after member 'x'");
  ExpectParseError("struct a_t {\n  int32_t x;\n", 3, "missing its closing '}'");
  ExpectParseError("struct a_t {\n  int32_t x;\n  /* never closed\n}\n", 3,
                   "unterminated /* comment");
  ExpectParseError("package p;\n\nstruct a_t {\n  int32_t x;\n  double x;\n}\n", 5,
                   "duplicate field name 'x'");
  ExpectParseError("struct a_t {\n  double v[n];\n  int32_t n;\n}\n", 2,
                   "'n' of 'v' is not a member declared before it");
  ExpectParseError("struct a_t {\n  double n;\n  double v[n];\n}\n", 3,
                   "must be a scalar int8_t/int16_t/int32_t/int64_t member");
  ExpectParseError("struct a_t {\n  int32_t n[2];\n  double v[n];\n}\n", 3, "must be a scalar");
  ExpectParseError("struct a_t {\n  double v[-1];\n}\n", 2, "decimal integer");
  ExpectParseError("struct a_t {\n  double v[3;\n}\n", 2, "expected ']'");
  ExpectParseError("struct a_t {\n  const int8_t X = 128;\n}\n", 2, "not a valid int8_t");
  ExpectParseError("struct a_t {\n  const double X = abc;\n}\n", 2, "expected a number");
  ExpectParseError("struct a_t {\n  const string S = 1;\n}\n", 2, "constants must be");
  ExpectParseError("struct a_t {\n  const int32_t N = 3;\n  double v[N];\n}\n", 3, "is a constant");
  ExpectParseError("struct a_t {\n  int32_t x; @\n}\n", 2, "unexpected character '@'");
  ExpectParseError("\n\nstruct {\n}\n", 3, "expected a struct name");
  ExpectParseError("int32_t x;\n", 1, "expected 'struct'");
  ExpectParseError("struct a_t { int32_t x; }\npackage p;\n", 2, "'package' must come first");
  ExpectParseError("struct a_t {\n  int32_t struct;\n}\n", 2, "expected a field name");
  ExpectParseError("struct a_t {\n  int32_t x;\nstruct b_t {\n", 3, "expected a type");
  ExpectParseError("enum e_t { A = 1 }\n", 1, "'enum' is not supported");
}

TEST(TypeRegistryTest, UnknownNestedTypeAndDuplicateStructAreErrors) {
  {
    TypeRegistry registry;
    registry.AddText("package p;\nstruct a_t {\n  b_t child;\n}\n", "a.lcm");
    try {
      registry.Finalize();
      ADD_FAILURE() << "unknown type accepted";
    } catch (const ParseError& error) {
      EXPECT_EQ(error.line(), 3);
      EXPECT_NE(error.message().find("unknown type 'p.b_t' of member 'child'"), std::string::npos)
          << error.what();
    }
  }
  {
    TypeRegistry registry;
    registry.AddText("package p;\nstruct a_t { int8_t x; }\n", "one.lcm");
    registry.AddText("package p;\n\nstruct a_t { int8_t y; }\n", "two.lcm");
    try {
      registry.Finalize();
      ADD_FAILURE() << "duplicate struct accepted";
    } catch (const ParseError& error) {
      EXPECT_NE(std::string(error.what()).find("'p.a_t' is also defined at"), std::string::npos)
          << error.what();
    }
  }
}

TEST(TypeRegistryTest, MissingFileAndFolderAreErrors) {
  TypeRegistry registry;
  EXPECT_THROW(registry.AddFile("/nonexistent/x.lcm"), ParseError);
  EXPECT_THROW(registry.AddDirectory("/nonexistent/dir"), ParseError);
}

}  // namespace
}  // namespace quadsag::lcmreflect
