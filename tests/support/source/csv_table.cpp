#include "mwd/test/csv_table.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mwd::test {

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  throw std::out_of_range("no column " + name);
}

const std::string& CsvTable::cell(std::size_t row, const std::string& name) const {
  return rows.at(row).at(column(name));
}

double CsvTable::number(std::size_t row, const std::string& name) const {
  return std::stod(cell(row, name));
}

CsvTable parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::size_t> record_lines;
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  bool blank = true;  // nothing on this record yet
  std::size_t line = 1;
  std::size_t record_line = 1;
  const auto end_record = [&] {
    if (!blank) {
      fields.push_back(field);
      records.push_back(fields);
      record_lines.push_back(record_line);
    }
    fields.clear();
    field.clear();
    blank = true;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (blank) record_line = line;
    if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') continue;
    if (c == '\n') {
      end_record();
      ++line;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
      blank = false;
    } else if (c == '"' && field.empty()) {
      quoted = true;
      blank = false;
    } else {
      field += c;
      blank = false;
    }
  }
  if (quoted) ADD_FAILURE() << "CSV: a quote opened on line " << record_line << " never closes";
  end_record();

  CsvTable table;
  if (records.empty()) return table;
  table.header = records.front();
  for (std::size_t r = 1; r < records.size(); ++r) {
    EXPECT_EQ(records[r].size(), table.header.size())
        << "CSV line " << record_lines[r] << " has " << records[r].size() << " fields, the header "
        << table.header.size();
    table.rows.push_back(std::move(records[r]));
  }
  return table;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot read " << path;
    return {};
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CsvTable load_csv(const std::string& path) {
  return parse_csv(read_text_file(path));
}

}  // namespace mwd::test
