// The rules, after RFC 4180: a field is quoted only if its first character is a quote; inside,
// "" is a quote and line breaks are data, kept as written (CRLF stays CRLF). A quote anywhere
// else in an unquoted field, text between a closing quote and the next comma, a CR that ends no
// line, and a quote still open at the end of input are parse errors "line L, column C (field F):
// what", columns counted in bytes from 1. Spaces are data, except around numbers.
#include "mwd/common/csv.hpp"

#include <charconv>
#include <exception>
#include <string>
#include <system_error>
#include <utility>

namespace mwd::common {
namespace {

using core::Result;
using core::Status;
using core::StatusCode;

// One record's state machine, fed a character at a time. The reader and parse_csv_record share
// it so that a record reads the same from a stream as from its text. After an error it keeps
// going to the end of the record, so that the next record starts in the right place, and keeps
// the offending characters in the field as written.
class RecordParser {
 public:
  explicit RecordParser(std::size_t line_number) : line_(line_number) {}

  // Returns true when c ended the record (an unquoted line feed).
  bool feed(char c) {
    ++column_;
    if (in_quotes_) {
      if (c == '"') {
        in_quotes_ = false;
        after_quote_ = true;
      } else {
        field_ += c;
        if (c == '\n') next_line();
      }
      return false;
    }
    if (pending_cr_) {
      pending_cr_ = false;
      if (c == '\n') {
        end_field();
        return true;
      }
      // A CR that ends no line is data; keep it, but say the file is odd (old Mac line ends?).
      fail_at(column_ - 1, "carriage return outside quotes");
      after_quote_ = false;
      field_ += '\r';
    }
    if (after_quote_ && c == '"') {
      // "" inside a quoted field: a literal quote, and the field is still open.
      field_ += '"';
      in_quotes_ = true;
      after_quote_ = false;
      return false;
    }
    switch (c) {
      case '\n':
        end_field();
        return true;
      case '\r':
        pending_cr_ = true;  // CRLF ends the record; decided by the next character
        return false;
      case ',':
        end_field();
        return false;
      case '"':
        if (field_.empty() && !quoted_) {
          in_quotes_ = true;
          quoted_ = true;
          quote_line_ = line_;
          quote_column_ = column_;
        } else {
          fail_at(column_, "stray quote in an unquoted field");
          field_ += c;
        }
        return false;
      default:
        if (after_quote_) {
          fail_at(column_, "text after the closing quote");
          after_quote_ = false;
        }
        field_ += c;
        return false;
    }
  }

  bool in_quotes() const { return in_quotes_; }

  // Ends the record at the end of the input.
  CsvRecord finish(std::size_t start_line) {
    if (in_quotes_) {
      fail(quote_line_, quote_column_, "quoted field never closed");
    }
    // A CR as the very last character is a line end without its LF.
    pending_cr_ = false;
    end_field();
    return take(start_line);
  }

  CsvRecord take(std::size_t start_line) {
    CsvRecord record;
    record.fields = std::move(fields_);
    record.line_number = start_line;
    record.status = std::move(status_);
    return record;
  }

  std::size_t line() const { return line_; }

 private:
  void next_line() {
    ++line_;
    column_ = 0;
  }

  void end_field() {
    fields_.push_back(std::move(field_));
    field_.clear();
    quoted_ = false;
    after_quote_ = false;
  }

  void fail_at(std::size_t column, const char* what) { fail(line_, column, what); }

  // Keeps the first error: later ones are usually its echoes.
  void fail(std::size_t line, std::size_t column, const char* what) {
    if (!status_.ok()) return;
    status_ = Status(StatusCode::kParseError,
                     "line " + std::to_string(line) + ", column " + std::to_string(column) +
                         " (field " + std::to_string(fields_.size() + 1) + "): " + what);
  }

  std::vector<std::string> fields_;
  std::string field_;
  bool in_quotes_ = false;    // inside a quoted field
  bool after_quote_ = false;  // just after a quote that closed (or doubles) a quote
  bool quoted_ = false;       // the current field opened with a quote
  bool pending_cr_ = false;   // an unquoted CR, waiting for its LF
  std::size_t line_;
  std::size_t column_ = 0;  // 1-based column of the last character fed
  std::size_t quote_line_ = 0;
  std::size_t quote_column_ = 0;
  Status status_;
};

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

std::string quote_for_message(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string shown(text.substr(0, kMaxShown));
  if (text.size() > kMaxShown) shown += "...";
  return "\"" + shown + "\"";
}

}  // namespace

std::optional<CsvRecord> CsvReader::next() {
  std::string line;
  try {
    // Skip blank lines between records.
    while (true) {
      if (!std::getline(in_, line)) return std::nullopt;
      ++line_number_;
      if (!line.empty() && line != "\r") break;
    }
    const std::size_t start_line = line_number_;
    RecordParser parser(start_line);
    while (true) {
      for (const char c : line) parser.feed(c);
      // getline stops at EOF without a LF as well; only a real LF goes to the parser.
      const bool had_newline = !in_.eof();
      if (!had_newline) return parser.finish(start_line);
      if (parser.feed('\n')) return parser.take(start_line);
      // Inside a quoted field: the record goes on with the next line.
      if (!std::getline(in_, line)) return parser.finish(start_line);
      ++line_number_;
    }
  } catch (const std::exception& error) {
    // Only a stream with exceptions() enabled or an allocation failure gets here.
    CsvRecord record;
    record.line_number = line_number_;
    record.status =
        Status(StatusCode::kIoError, "line " + std::to_string(line_number_) + ": " + error.what());
    return record;
  }
}

CsvRecord parse_csv_record(std::string_view text, std::size_t line_number) {
  RecordParser parser(line_number);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (parser.feed(text[i])) {
      // One line end may close the text; anything after it is another record.
      CsvRecord record = parser.take(line_number);
      if (i + 1 < text.size() && record.status.ok()) {
        record.status = Status(StatusCode::kParseError, "line " + std::to_string(parser.line()) +
                                                            ": text after the end of the record");
      }
      return record;
    }
  }
  return parser.finish(line_number);
}

std::string format_csv_field(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string quoted;
  quoted.reserve(field.size() + 2);
  quoted += '"';
  for (const char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

std::string format_csv_row(const std::vector<std::string>& fields) {
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) row += ',';
    row += format_csv_field(fields[i]);
  }
  return row;
}

Result<double> parse_csv_number(std::string_view field) {
  std::string_view text = field;
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  if (text.empty()) return Status(StatusCode::kParseError, "empty");
  // from_chars is locale-independent, but it takes no leading '+'.
  std::string_view digits = text;
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '-' || digits.front() == '+') {
      return Status(StatusCode::kParseError, "not a number: " + quote_for_message(field));
    }
  }
  double value = 0.0;
  const char* const end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    return Status(StatusCode::kParseError,
                  "number out of the range of double: " + quote_for_message(field));
  }
  if (ec != std::errc() || ptr != end) {
    return Status(StatusCode::kParseError, "not a number: " + quote_for_message(field));
  }
  return value;
}

}  // namespace mwd::common
