// CSV reading and writing: RFC 4180 quoting, records across lines, CRLF, malformed input
// reported with its place, and strict numbers.

#include "mwd/common/csv.hpp"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace mwd::common {
namespace {

using Fields = std::vector<std::string>;

std::vector<CsvRecord> read_all(const std::string& text) {
  std::istringstream in(text);
  CsvReader reader(in);
  std::vector<CsvRecord> records;
  while (std::optional<CsvRecord> record = reader.next()) records.push_back(std::move(*record));
  return records;
}

bool mentions(const core::Status& status, const std::string& text) {
  return status.message().find(text) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// parse_csv_record

TEST(CsvTest, splits_plain_fields_on_commas) {
  // GIVEN a plain record with an empty field in the middle and at the end
  // WHEN parsed
  const CsvRecord record = parse_csv_record("a,b,,d,");
  // THEN every field is kept, empty ones too
  EXPECT_TRUE(record.status.ok());
  EXPECT_EQ(record.fields, (Fields{"a", "b", "", "d", ""}));
}

TEST(CsvTest, keeps_spaces_as_part_of_fields) {
  // GIVEN fields with surrounding spaces
  // WHEN parsed
  const CsvRecord record = parse_csv_record(" a , b");
  // THEN the spaces are data (RFC 4180)
  EXPECT_EQ(record.fields, (Fields{" a ", " b"}));
}

TEST(CsvTest, reads_an_empty_record_as_one_empty_field) {
  // GIVEN empty text
  // WHEN parsed
  const CsvRecord record = parse_csv_record("");
  // THEN it is one empty field, the inverse of format_csv_row({""})
  EXPECT_TRUE(record.status.ok());
  EXPECT_EQ(record.fields, (Fields{""}));
}

TEST(CsvTest, unquotes_quoted_fields_with_doubled_quotes) {
  // GIVEN quoted fields holding commas, doubled quotes and nothing at all
  // WHEN parsed
  const CsvRecord record = parse_csv_record(R"("a,b","say ""hi""","",x)");
  // THEN quotes are removed and "" reads as one quote
  EXPECT_TRUE(record.status.ok()) << record.status.message();
  EXPECT_EQ(record.fields, (Fields{"a,b", "say \"hi\"", "", "x"}));
}

TEST(CsvTest, keeps_line_breaks_inside_quotes) {
  // GIVEN a record whose quoted field spans lines with LF and CRLF
  // WHEN parsed
  const CsvRecord record = parse_csv_record("1,\"two\nlines\r\nthree\",4");
  // THEN the line breaks are part of the field, as written
  EXPECT_TRUE(record.status.ok());
  EXPECT_EQ(record.fields, (Fields{"1", "two\nlines\r\nthree", "4"}));
}

TEST(CsvTest, accepts_one_trailing_line_end) {
  // GIVEN records ending in LF, CRLF and a bare CR at the end of the text
  // WHEN parsed
  // THEN the line end is not part of the last field
  for (const char* text : {"a,b\n", "a,b\r\n", "a,b\r", "a,\"b\"\r\n"}) {
    const CsvRecord record = parse_csv_record(text);
    EXPECT_TRUE(record.status.ok()) << text;
    EXPECT_EQ(record.fields, (Fields{"a", "b"})) << text;
  }
}

TEST(CsvTest, rejects_text_after_the_end_of_the_record) {
  // GIVEN two records' text
  // WHEN parsed as one
  const CsvRecord record = parse_csv_record("a,b\nc,d");
  // THEN the first parses and the rest is an error
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_EQ(record.fields, (Fields{"a", "b"}));
}

TEST(CsvTest, rejects_a_stray_quote_naming_line_and_column) {
  // GIVEN a quote in the middle of an unquoted field, on line 12 of a file
  // WHEN parsed
  const CsvRecord record = parse_csv_record("1.0,ab\"c,3", 12);
  // THEN it is a parse error that says where
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(record.status, "line 12, column 7")) << record.status.message();
  EXPECT_TRUE(mentions(record.status, "field 2")) << record.status.message();
  EXPECT_TRUE(mentions(record.status, "stray quote")) << record.status.message();
  // AND the fields hold what parsed, the quote kept as written
  EXPECT_EQ(record.fields, (Fields{"1.0", "ab\"c", "3"}));
  EXPECT_EQ(record.line_number, 12u);
}

TEST(CsvTest, rejects_a_quote_after_leading_spaces) {
  // GIVEN a quoted field preceded by a space
  // WHEN parsed
  const CsvRecord record = parse_csv_record("a, \"b\"");
  // THEN the quote is stray: quoting must start the field
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(record.status, "column 4")) << record.status.message();
}

TEST(CsvTest, rejects_text_after_a_closing_quote) {
  // GIVEN a quoted field followed by more text before the comma
  // WHEN parsed
  const CsvRecord record = parse_csv_record("\"ab\"c,d");
  // THEN it is an error at the first character after the quote
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(record.status, "column 5")) << record.status.message();
  EXPECT_EQ(record.fields, (Fields{"abc", "d"}));
}

TEST(CsvTest, rejects_an_unterminated_quote_naming_where_it_opened) {
  // GIVEN a record from line 5 whose third field opens a quote that never closes
  // WHEN parsed
  const CsvRecord record = parse_csv_record("a,b,\"c\nd", 5);
  // THEN the error names the line and column where the quoted field began
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(record.status, "line 5, column 5")) << record.status.message();
  EXPECT_TRUE(mentions(record.status, "never closed")) << record.status.message();
  // AND the open field holds the rest of the text
  EXPECT_EQ(record.fields, (Fields{"a", "b", "c\nd"}));
}

TEST(CsvTest, counts_lines_inside_a_record_for_messages) {
  // GIVEN a stray quote on the third physical line of a record that starts on line 7
  // WHEN parsed
  const CsvRecord record = parse_csv_record("\"one\ntwo\nthree\",x\"y", 7);
  // THEN the error is placed on line 9, where it is
  EXPECT_TRUE(mentions(record.status, "line 9, column 9")) << record.status.message();
}

TEST(CsvTest, flags_a_carriage_return_that_ends_no_line) {
  // GIVEN a bare CR inside an unquoted field
  // WHEN parsed
  const CsvRecord record = parse_csv_record("a\rb,c");
  // THEN it is kept but reported
  EXPECT_EQ(record.status.code(), core::StatusCode::kParseError);
  EXPECT_EQ(record.fields, (Fields{"a\rb", "c"}));
}

// ---------------------------------------------------------------------------------------------
// format_csv_field / format_csv_row

TEST(CsvTest, quotes_only_fields_that_need_it) {
  // GIVEN plain and special fields
  // WHEN formatted
  // THEN only commas, quotes and line breaks cause quoting, and quotes are doubled
  EXPECT_EQ(format_csv_field("plain text"), "plain text");
  EXPECT_EQ(format_csv_field(""), "");
  EXPECT_EQ(format_csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(format_csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(format_csv_field("a\nb"), "\"a\nb\"");
  EXPECT_EQ(format_csv_field("a\rb"), "\"a\rb\"");
  EXPECT_EQ(format_csv_row({"1", "x,y", ""}), "1,\"x,y\",");
}

TEST(CsvTest, round_trips_awkward_fields) {
  // GIVEN fields made of every awkward character
  const Fields fields{"", ",", "\"", "\"\"", "\n", "\r\n", "\r", " a ", "a\"b", "x,\"y\"\nz", ""};
  // WHEN formatted and parsed back
  const CsvRecord record = parse_csv_record(format_csv_row(fields));
  // THEN they are unchanged
  EXPECT_TRUE(record.status.ok()) << record.status.message();
  EXPECT_EQ(record.fields, fields);
}

// ---------------------------------------------------------------------------------------------
// CsvReader

TEST(CsvTest, reads_records_with_their_line_numbers) {
  // GIVEN a file with a header, blank lines and a record spanning two lines
  const std::string text = "t,inc\n\n1,\"multi\nline\"\n\r\n2,3\n";
  // WHEN read
  const std::vector<CsvRecord> records = read_all(text);
  // THEN blank lines are skipped and each record knows its first line
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].fields, (Fields{"t", "inc"}));
  EXPECT_EQ(records[0].line_number, 1u);
  EXPECT_EQ(records[1].fields, (Fields{"1", "multi\nline"}));
  EXPECT_EQ(records[1].line_number, 3u);
  EXPECT_EQ(records[2].fields, (Fields{"2", "3"}));
  EXPECT_EQ(records[2].line_number, 6u);
  for (const CsvRecord& record : records) EXPECT_TRUE(record.status.ok());
}

TEST(CsvTest, reads_crlf_files) {
  // GIVEN a CRLF file whose quoted field holds a CRLF, without a final line end
  const std::string text = "a,b\r\n\"c\r\nd\",e\r\nf,g";
  // WHEN read
  const std::vector<CsvRecord> records = read_all(text);
  // THEN no CR leaks into a field, except the one inside quotes
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0].fields, (Fields{"a", "b"}));
  EXPECT_EQ(records[1].fields, (Fields{"c\r\nd", "e"}));
  EXPECT_EQ(records[2].fields, (Fields{"f", "g"}));
  EXPECT_EQ(records[2].line_number, 4u);
}

TEST(CsvTest, reports_a_malformed_record_and_reads_on) {
  // GIVEN a bad record between good ones
  const std::string text = "1,2\n3,4\"x\n5,6\n";
  // WHEN read
  const std::vector<CsvRecord> records = read_all(text);
  // THEN the bad one carries an error naming line 2, and the next record is still read
  ASSERT_EQ(records.size(), 3u);
  EXPECT_TRUE(records[0].status.ok());
  EXPECT_EQ(records[1].status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(records[1].status, "line 2, column 4")) << records[1].status.message();
  EXPECT_EQ(records[1].line_number, 2u);
  EXPECT_TRUE(records[2].status.ok());
  EXPECT_EQ(records[2].fields, (Fields{"5", "6"}));
  EXPECT_EQ(records[2].line_number, 3u);
}

TEST(CsvTest, reports_an_unterminated_quote_at_end_of_input) {
  // GIVEN a quote opened on line 2 and never closed
  const std::string text = "a,b\nc,\"d\ne,f\n";
  // WHEN read
  const std::vector<CsvRecord> records = read_all(text);
  // THEN the second record runs to the end and says where the quote opened
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[1].status.code(), core::StatusCode::kParseError);
  EXPECT_TRUE(mentions(records[1].status, "line 2, column 3")) << records[1].status.message();
  EXPECT_EQ(records[1].fields, (Fields{"c", "d\ne,f\n"}));
}

TEST(CsvTest, reads_the_same_records_as_parse_csv_record) {
  // GIVEN rows formatted from awkward fields, one per record
  const std::vector<Fields> rows{{"a", "b"}, {"x\ny", "\"q\""}, {"", "\r\n", ","}, {" "}};
  std::string text;
  for (const Fields& row : rows) text += format_csv_row(row) + "\n";
  // WHEN read back
  const std::vector<CsvRecord> records = read_all(text);
  // THEN every row comes back whole
  ASSERT_EQ(records.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_TRUE(records[i].status.ok()) << i;
    EXPECT_EQ(records[i].fields, rows[i]);
  }
}

TEST(CsvTest, returns_nothing_for_empty_or_blank_input) {
  // GIVEN empty input and input of blank lines only
  // WHEN read
  // THEN there are no records
  EXPECT_TRUE(read_all("").empty());
  EXPECT_TRUE(read_all("\n\r\n\n").empty());
}

// ---------------------------------------------------------------------------------------------
// parse_csv_number

TEST(CsvTest, parses_numbers_with_surrounding_spaces) {
  // GIVEN numbers in the forms a file holds
  // WHEN parsed
  // THEN they read exactly
  EXPECT_DOUBLE_EQ(*parse_csv_number("89.4"), 89.4);
  EXPECT_DOUBLE_EQ(*parse_csv_number("  -12.5e3\t"), -12.5e3);
  EXPECT_DOUBLE_EQ(*parse_csv_number("+7"), 7.0);
  EXPECT_DOUBLE_EQ(*parse_csv_number("1."), 1.0);
  EXPECT_DOUBLE_EQ(*parse_csv_number(".5"), 0.5);
  EXPECT_DOUBLE_EQ(*parse_csv_number("0"), 0.0);
}

TEST(CsvTest, parses_nan_and_infinity_for_qc_to_flag) {
  // GIVEN non-finite values as text
  // WHEN parsed
  // THEN they come through as such
  EXPECT_TRUE(std::isnan(*parse_csv_number("nan")));
  EXPECT_TRUE(std::isnan(*parse_csv_number(" NaN ")));
  EXPECT_EQ(*parse_csv_number("inf"), HUGE_VAL);
  EXPECT_EQ(*parse_csv_number("-inf"), -HUGE_VAL);
  EXPECT_EQ(*parse_csv_number("Infinity"), HUGE_VAL);
}

TEST(CsvTest, rejects_an_empty_number) {
  // GIVEN empty and all-space fields
  for (const char* text : {"", "   ", "\t"}) {
    // WHEN parsed
    const core::Result<double> number = parse_csv_number(text);
    // THEN the error says "empty"
    ASSERT_FALSE(number.ok());
    EXPECT_EQ(number.status().code(), core::StatusCode::kParseError);
    EXPECT_EQ(number.status().message(), "empty");
  }
}

TEST(CsvTest, rejects_anything_but_a_whole_number) {
  // GIVEN fields that only start like numbers, or are not numbers at all
  for (const char* text :
       {"1.5x", "1,5", "1 2", "abc", "--1", "+-1", "+", "-", "0x10", "1e", "e5", "1.2.3", "na"}) {
    // WHEN parsed
    const core::Result<double> number = parse_csv_number(text);
    // THEN it fails, quoting the field
    ASSERT_FALSE(number.ok()) << text;
    EXPECT_EQ(number.status().code(), core::StatusCode::kParseError);
    EXPECT_TRUE(mentions(number.status(), text)) << number.status().message();
  }
}

TEST(CsvTest, rejects_numbers_beyond_double) {
  // GIVEN a value too large for a double
  // WHEN parsed
  const core::Result<double> number = parse_csv_number("1e400");
  // THEN it fails instead of turning into infinity
  ASSERT_FALSE(number.ok());
  EXPECT_TRUE(mentions(number.status(), "range")) << number.status().message();
}

TEST(CsvTest, parses_numbers_whatever_the_c_locale) {
  // GIVEN a C locale with a decimal comma, when the system has one
  const char* const previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  const bool switched = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr ||
                        std::setlocale(LC_NUMERIC, "fr_FR.UTF-8") != nullptr;
  // WHEN a number with a decimal point is parsed
  const core::Result<double> number = parse_csv_number("89.4");
  std::setlocale(LC_NUMERIC, saved.c_str());
  // THEN it reads the same as in the "C" locale
  ASSERT_TRUE(number.ok());
  EXPECT_DOUBLE_EQ(*number, 89.4);
  if (!switched) GTEST_SKIP() << "no decimal-comma locale installed; checked in the C locale";
}

}  // namespace
}  // namespace mwd::common
