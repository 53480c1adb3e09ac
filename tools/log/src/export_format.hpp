// The pure parts of `quadsag_log export`: column union, CSV and JSON text.
#pragma once

#include <cstdint>
#include <list>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "quadsag/lcmreflect/decoder.hpp"

namespace quadsag::logtools {

// One exported cell: a column name and its text, plus how JSON should write it.
struct Cell {
  enum class Json { kNumber, kBoolean, kString };
  std::string name;
  std::string text;
  Json json = Json::kNumber;
};

// Cells of one decoded message: a byte array gives "<name>.length" and, when its bytes were
// included, "<name>.hex".
std::vector<Cell> MessageCells(const lcmreflect::DecodedMessage& message);

// The ordered union of the columns of many rows. A column first seen in a later row goes right
// after the column that precedes it in that row, so "d[2].x" lands after "d[1].x" even when the
// first rows had shorter arrays.
class ColumnUnion {
 public:
  void Add(const std::vector<Cell>& cells);
  std::vector<std::string> Columns() const { return {order_.begin(), order_.end()}; }
  size_t size() const { return order_.size(); }

 private:
  std::list<std::string> order_;
  std::unordered_map<std::string, std::list<std::string>::iterator> position_;
};

// RFC 4180 quoting, only when the text needs it.
std::string CsvEscape(std::string_view text);
// A JSON string literal (with the quotes); invalid UTF-8 bytes are written as \u00XX.
std::string JsonString(std::string_view text);

// Writes one row: `columns` order, empty cells for absent columns.
class CsvRowWriter {
 public:
  explicit CsvRowWriter(std::vector<std::string> columns);
  std::string Header() const;
  std::string Row(const std::vector<Cell>& cells);

 private:
  std::vector<std::string> columns_;
  std::unordered_map<std::string, size_t> index_;
  std::vector<const std::string*> row_;
};

// One JSON object on one line; non-finite numbers become null.
std::string JsonLine(const std::vector<Cell>& cells);

}  // namespace quadsag::logtools
