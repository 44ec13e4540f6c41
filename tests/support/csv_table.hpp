#pragma once
// A CSV text as a table for tests: the header and the rows, cells by column name.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/common/csv.hpp"

namespace mwd::test {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) ADD_FAILURE() << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  const std::string& cell(std::size_t row, const std::string& name) const {
    return rows.at(row).at(column(name));
  }
  double number(std::size_t row, const std::string& name) const {
    return std::stod(cell(row, name));
  }
};

inline CsvTable parse_csv_table(const std::string& text) {
  std::istringstream in(text);
  common::CsvReader reader(in);
  CsvTable table;
  if (auto header = reader.next()) table.header = header->fields;
  while (auto record = reader.next()) {
    EXPECT_TRUE(record->status.ok()) << record->status.message();
    table.rows.push_back(record->fields);
  }
  return table;
}

inline std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace mwd::test
