#include "export_format.hpp"

#include <gtest/gtest.h>

#include "quadsag/lcmreflect/decoder.hpp"
#include "types_dir.hpp"

namespace quadsag::logtools {
namespace {

std::vector<Cell> Cells(std::initializer_list<const char*> names) {
  std::vector<Cell> cells;
  for (const char* name : names) cells.push_back({name, std::string("v") + name});
  return cells;
}

TEST(ColumnUnionTest, LaterLongerArraysKeepTheirPlace) {
  ColumnUnion columns;
  columns.Add(Cells({"t", "n", "d[0].x", "d[0].y", "after"}));
  columns.Add(Cells({"t", "n", "after"}));
  columns.Add(Cells({"t", "n", "d[0].x", "d[0].y", "d[1].x", "d[1].y", "after"}));
  columns.Add(Cells({"t", "n", "d[0].x", "d[0].y", "after", "extra"}));
  const std::vector<std::string> expected = {"t",      "n",      "d[0].x", "d[0].y",
                                             "d[1].x", "d[1].y", "after",  "extra"};
  EXPECT_EQ(columns.Columns(), expected);
}

TEST(ColumnUnionTest, NewLeadingColumnGoesFirst) {
  ColumnUnion columns;
  columns.Add(Cells({"b", "c"}));
  columns.Add(Cells({"a", "b"}));
  EXPECT_EQ(columns.Columns(), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(CsvTest, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvEscape("plain text"), "plain text");
  EXPECT_EQ(CsvEscape("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvEscape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvEscape("two\nlines"), "\"two\nlines\"");
}

TEST(CsvTest, MissingCellsAreEmpty) {
  CsvRowWriter writer({"t", "d[0]", "d[1]", "s"});
  EXPECT_EQ(writer.Header(), "t,d[0],d[1],s\n");
  std::vector<Cell> cells = {{"t", "1"}, {"d[0]", "2.5"}, {"s", "x,y", Cell::Json::kString}};
  EXPECT_EQ(writer.Row(cells), "1,2.5,,\"x,y\"\n");
  cells = {{"t", "2"}, {"d[0]", "3"}, {"d[1]", "4"}, {"s", ""}};
  EXPECT_EQ(writer.Row(cells), "2,3,4,\n");
}

TEST(JsonTest, TypesAndEscapes) {
  const std::vector<Cell> cells = {{"n", "3"},
                                   {"x", "nan"},
                                   {"ok", "1", Cell::Json::kBoolean},
                                   {"s", "q\"\\\n\x01", Cell::Json::kString},
                                   {"u", "\xc3\xa9\xff", Cell::Json::kString}};
  EXPECT_EQ(JsonLine(cells),
            "{\"n\":3,\"x\":null,\"ok\":true,\"s\":\"q\\\"\\\\\\n\\u0001\","
            "\"u\":\"\xc3\xa9\\u00ff\"}\n");
}

TEST(MessageCellsTest, ByteArraysGiveLengthAndOptionalHex) {
  lcmreflect::DecodedMessage message;
  lcmreflect::Field image;
  image.name = "color";
  image.kind = lcmreflect::FieldKind::kBytes;
  image.integer = 1000;
  lcmreflect::Field small = image;
  small.name = "depth";
  small.integer = 2;
  small.text = std::string("\x01\xfe", 2);
  small.bytes_included = true;
  message.fields = {image, small};
  const std::vector<Cell> cells = MessageCells(message);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[0].name, "color.length");
  EXPECT_EQ(cells[0].text, "1000");
  EXPECT_EQ(cells[1].name, "depth.length");
  EXPECT_EQ(cells[2].name, "depth.hex");
  EXPECT_EQ(cells[2].text, "01fe");
}

TEST(TypesDirTest, DefaultFindsTheProjectTypesAndOverrideIsChecked) {
  std::string from;
  const lcmreflect::TypeRegistry registry = LoadTypes("", &from);
  EXPECT_NE(registry.FindByName("quadsag.heartbeat_t"), nullptr) << from;
  EXPECT_THROW(LoadTypes("/nonexistent/types", nullptr), std::runtime_error);
  EXPECT_NE(LoadTypes(std::string(QUADSAG_SOURCE_DIR) + "/lcmtypes", nullptr)
                .FindByName("quadsag.robot_state_t"),
            nullptr);
}

}  // namespace
}  // namespace quadsag::logtools
