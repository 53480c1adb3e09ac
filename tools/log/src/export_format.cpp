#include "export_format.hpp"

#include <algorithm>
#include <cstdio>

namespace quadsag::logtools {

std::vector<Cell> MessageCells(const lcmreflect::DecodedMessage& message) {
  using lcmreflect::FieldKind;
  std::vector<Cell> cells;
  cells.reserve(message.fields.size() + 2);
  for (const lcmreflect::Field& field : message.fields) {
    switch (field.kind) {
      case FieldKind::kBytes:
        cells.push_back(
            {field.name + ".length", std::to_string(field.integer), Cell::Json::kNumber});
        if (field.bytes_included) {
          cells.push_back({field.name + ".hex", FieldValueText(field), Cell::Json::kString});
        }
        break;
      case FieldKind::kString:
        cells.push_back({field.name, field.text, Cell::Json::kString});
        break;
      case FieldKind::kBoolean:
        cells.push_back({field.name, FieldValueText(field), Cell::Json::kBoolean});
        break;
      default:
        cells.push_back({field.name, FieldValueText(field), Cell::Json::kNumber});
        break;
    }
  }
  return cells;
}

void ColumnUnion::Add(const std::vector<Cell>& cells) {
  auto cursor = order_.end();  // insert new columns after this one (front when none yet)
  for (const Cell& cell : cells) {
    const auto found = position_.find(cell.name);
    if (found != position_.end()) {
      cursor = found->second;
      continue;
    }
    const auto where = cursor == order_.end() ? order_.begin() : std::next(cursor);
    cursor = order_.insert(where, cell.name);
    position_.emplace(cell.name, cursor);
  }
}

std::string CsvEscape(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

namespace {

// Length of the valid UTF-8 sequence at text[i], or 0 when it is not valid.
size_t Utf8SequenceLength(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  size_t length = 0;
  if (lead >= 0xc2 && lead <= 0xdf) {
    length = 2;
  } else if (lead >= 0xe0 && lead <= 0xef) {
    length = 3;
  } else if (lead >= 0xf0 && lead <= 0xf4) {
    length = 4;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return 0;
  }
  return length;
}

}  // namespace

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  char escape[8];
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20) {
      std::snprintf(escape, sizeof(escape), "\\u%04x", c);
      out += escape;
    } else if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (const size_t length = Utf8SequenceLength(text, i); length > 0) {
      out.append(text.substr(i, length));
      i += length - 1;
    } else {
      std::snprintf(escape, sizeof(escape), "\\u%04x", c);
      out += escape;
    }
  }
  out += '"';
  return out;
}

CsvRowWriter::CsvRowWriter(std::vector<std::string> columns) : columns_(std::move(columns)) {
  for (size_t i = 0; i < columns_.size(); ++i) index_.emplace(columns_[i], i);
  row_.resize(columns_.size());
}

std::string CsvRowWriter::Header() const {
  std::string line;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvEscape(columns_[i]);
  }
  line += '\n';
  return line;
}

std::string CsvRowWriter::Row(const std::vector<Cell>& cells) {
  std::fill(row_.begin(), row_.end(), nullptr);
  for (const Cell& cell : cells) {
    const auto found = index_.find(cell.name);
    if (found != index_.end()) row_[found->second] = &cell.text;
  }
  std::string line;
  for (size_t i = 0; i < row_.size(); ++i) {
    if (i > 0) line += ',';
    if (row_[i] != nullptr) line += CsvEscape(*row_[i]);
  }
  line += '\n';
  return line;
}

std::string JsonLine(const std::vector<Cell>& cells) {
  std::string line = "{";
  for (size_t i = 0; i < cells.size(); ++i) {
    const Cell& cell = cells[i];
    if (i > 0) line += ',';
    line += JsonString(cell.name);
    line += ':';
    switch (cell.json) {
      case Cell::Json::kString:
        line += JsonString(cell.text);
        break;
      case Cell::Json::kBoolean:
        line += cell.text == "1" ? "true" : "false";
        break;
      case Cell::Json::kNumber:
        if (cell.text == "nan" || cell.text == "inf" || cell.text == "-inf") {
          line += "null";
        } else {
          line += cell.text;
        }
        break;
    }
  }
  line += "}\n";
  return line;
}

}  // namespace quadsag::logtools
