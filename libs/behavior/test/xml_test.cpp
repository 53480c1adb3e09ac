// The strict XML parser.
#include "quadsag/behavior/xml.hpp"

#include <gtest/gtest.h>

namespace quadsag::behavior {
namespace {

std::string Error(const std::string& text) {
  std::string error;
  EXPECT_EQ(ParseXml(text, "x.xml", &error), nullptr);
  return error;
}

TEST(XmlTest, ParsesElementsAttributesCommentsAndEntities) {
  const std::string text =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- header -->\n"
      "<root a=\"1\" b='two'>\n"
      "  <child x=\"&lt;&gt;&amp;&quot;&apos;&#65;&#x42;\"/>\n"
      "  <!-- inside -->\n"
      "  <other>\n   some &amp; text \n  </other>\n"
      "</root>\n<!-- trailer -->\n";
  std::string error;
  auto root = ParseXml(text, "x.xml", &error);
  ASSERT_NE(root, nullptr) << error;
  EXPECT_EQ(root->name, "root");
  EXPECT_EQ(root->line, 3);
  ASSERT_EQ(root->attributes.size(), 2u);
  EXPECT_EQ(root->FindAttribute("b")->value, "two");
  ASSERT_EQ(root->children.size(), 2u);
  EXPECT_EQ(root->children[0]->FindAttribute("x")->value, "<>&\"'AB");
  EXPECT_EQ(root->children[0]->line, 4);
  EXPECT_EQ(root->children[1]->text, "some & text");
  EXPECT_EQ(root->children[1]->line, 6);
}

TEST(XmlTest, Utf8CharacterReference) {
  std::string error;
  auto root = ParseXml("<r v=\"&#x3C0;\"/>", "x.xml", &error);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->FindAttribute("v")->value, "\xCF\x80");
}

TEST(XmlTest, ErrorsNameTheLine) {
  EXPECT_EQ(Error("<a>\n<b>\n</a>"),
            "x.xml:3: closing tag </a> does not match <b> opened on line 2");
  EXPECT_EQ(Error("<a>\n<b/>\n"), "x.xml:1: element <a> is never closed");
  EXPECT_EQ(Error("<a x=\"1\" x=\"2\"/>"), "x.xml:1: duplicate attribute 'x' in <a>");
  EXPECT_EQ(Error("<a x=1/>"), "x.xml:1: attribute value must be quoted");
  EXPECT_EQ(Error("<a\n x=\"&nbsp;\"/>"), "x.xml:2: unknown entity '&nbsp;'");
  EXPECT_EQ(Error("<a x=\"a & b\"/>"),
            "x.xml:1: unterminated entity reference (a bare '&' must be written &amp;)");
  EXPECT_EQ(Error("<a>\n<!-- oops\n</a>"), "x.xml:2: unterminated comment");
  EXPECT_EQ(Error("<a/><b/>"), "x.xml:1: content after the root element");
  EXPECT_EQ(Error("\n\n"), "x.xml:3: document has no root element");
  EXPECT_EQ(Error("<!DOCTYPE a><a/>"), "x.xml:1: DOCTYPE and CDATA are not supported");
  EXPECT_EQ(Error("<a><![CDATA[x]]></a>"),
            "x.xml:1: CDATA, DOCTYPE and processing instructions are not supported");
  EXPECT_EQ(Error("<a x=\"1\"y=\"2\"/>"), "x.xml:1: expected whitespace between attributes");
  EXPECT_EQ(Error("<a x=\"<\"/>"), "x.xml:1: '<' is not allowed in an attribute value");
  EXPECT_EQ(Error("<a x=\"&#0;\"/>"), "x.xml:1: character reference to NUL");
  EXPECT_EQ(Error("<a"), "x.xml:1: unterminated tag <a>");
}

TEST(XmlTest, DeepNestingIsRejectedNotACrash) {
  std::string deep;
  for (int i = 0; i < 1000; ++i) deep += "<a>";
  EXPECT_EQ(Error(deep), "x.xml:1: elements nested deeper than 256 levels");
}

}  // namespace
}  // namespace quadsag::behavior
