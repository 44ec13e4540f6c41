#include "mwd/common/geomagnetic_model.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "mwd/common/text_file.hpp"
#include "mwd_embedded_wmm2020.hpp"
#include "mwd_embedded_wmm2025.hpp"

namespace mwd::common {
namespace {

using core::Status;
using core::StatusCode;

Status parse_error(const std::string& where, std::size_t line, const std::string& message) {
  return {StatusCode::kParseError, where + ":" + std::to_string(line) + ": " + message};
}

std::vector<std::string> split_whitespace(std::string_view line) {
  std::vector<std::string> words;
  std::istringstream in{std::string(line)};
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

bool parse_number(const std::string& word, double& value) {
  char* end = nullptr;
  value = std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0' && std::isfinite(value);
}

bool parse_small_int(const std::string& word, int& value) {
  double number = 0.0;
  if (!parse_number(word, number) || number != std::floor(number) || number < 0.0 ||
      number > 1000.0) {
    return false;
  }
  value = static_cast<int>(number);
  return true;
}

bool is_terminator(const std::string& line) {
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos) return false;
  return line.find_first_not_of("9 \t\r", first) == std::string::npos;
}

struct Entry {
  int n, m;
  double g, h, g_dot, h_dot;
  std::size_t line;
};

}  // namespace

core::Result<core::GeomagneticCoefficients> parse_cof(std::string_view text,
                                                      const std::string& where) {
  std::istringstream in{std::string(text)};
  std::string line;
  std::size_t line_number = 0;
  core::GeomagneticCoefficients model;

  // The header: epoch, model name, release date.
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") != std::string::npos) break;
  }
  const auto header = split_whitespace(line);
  if (header.size() != 3 || !parse_number(header[0], model.epoch_year) ||
      model.epoch_year < 1900.0 || model.epoch_year > 2200.0) {
    return parse_error(where, line_number,
                       "unknown format: expected a WMM .COF header 'epoch name release-date' "
                       "(e.g. '2025.0 WMM-2025 11/13/2024')");
  }
  model.name = header[1];
  model.valid_from_year = model.epoch_year;
  model.valid_until_year = model.epoch_year + kWmmValidityYears;

  std::vector<Entry> entries;
  int degree = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (is_terminator(line)) break;
    const auto words = split_whitespace(line);
    Entry e{0, 0, 0.0, 0.0, 0.0, 0.0, line_number};
    if (words.size() != 6 || !parse_small_int(words[0], e.n) || !parse_small_int(words[1], e.m) ||
        !parse_number(words[2], e.g) || !parse_number(words[3], e.h) ||
        !parse_number(words[4], e.g_dot) || !parse_number(words[5], e.h_dot)) {
      return parse_error(where, line_number,
                         "expected 'n m g h g_dot h_dot' (six numbers), got '" + line + "'");
    }
    if (e.n < 1 || e.n > core::kMaxGeomagneticDegree || e.m > e.n) {
      return parse_error(where, line_number,
                         "degree " + std::to_string(e.n) + " order " + std::to_string(e.m) +
                             " is out of range (1 <= n <= " +
                             std::to_string(core::kMaxGeomagneticDegree) + ", m <= n)");
    }
    degree = std::max(degree, e.n);
    entries.push_back(e);
  }
  if (entries.empty()) return parse_error(where, line_number, "no coefficients");

  model.degree = degree;
  const auto count = static_cast<std::size_t>(core::geomagnetic_coefficient_count(degree));
  model.g_nT.assign(count, 0.0);
  model.h_nT.assign(count, 0.0);
  model.g_dot_nT_per_year.assign(count, 0.0);
  model.h_dot_nT_per_year.assign(count, 0.0);
  std::vector<std::size_t> seen_at(count, 0);
  for (const Entry& e : entries) {
    const auto i = static_cast<std::size_t>(core::geomagnetic_index(e.n, e.m));
    if (seen_at[i] != 0) {
      return parse_error(where, e.line,
                         "degree " + std::to_string(e.n) + " order " + std::to_string(e.m) +
                             " given twice (first on line " + std::to_string(seen_at[i]) + ")");
    }
    seen_at[i] = e.line;
    model.g_nT[i] = e.g;
    model.h_nT[i] = e.h;
    model.g_dot_nT_per_year[i] = e.g_dot;
    model.h_dot_nT_per_year[i] = e.h_dot;
  }
  for (int n = 1; n <= degree; ++n) {
    for (int m = 0; m <= n; ++m) {
      if (seen_at[static_cast<std::size_t>(core::geomagnetic_index(n, m))] == 0) {
        return parse_error(where, line_number,
                           "missing degree " + std::to_string(n) + " order " + std::to_string(m) +
                               " (the model has degree " + std::to_string(degree) + ")");
      }
    }
  }
  if (Status s = core::validate_geomagnetic_coefficients(model); !s.ok()) {
    return Status{StatusCode::kParseError, where + ": " + s.message()};
  }
  return model;
}

core::Result<core::GeomagneticCoefficients> load_cof_file(const std::string& path) {
  auto text = read_text_file(path, "geomagnetic model file");
  if (!text.ok()) return text.status();
  return parse_cof(*text, path);
}

const std::vector<std::string>& builtin_geomagnetic_models() {
  static const std::vector<std::string> kNames{"wmm2025", "wmm2020"};
  return kNames;
}

core::Result<core::GeomagneticCoefficients> builtin_geomagnetic_model(std::string_view name) {
  if (name == "wmm2025") return parse_cof(kEmbeddedWmm2025, "WMM2025.COF");
  if (name == "wmm2020") return parse_cof(kEmbeddedWmm2020, "WMM2020.COF");
  return Status{StatusCode::kInvalidArgument,
                "unknown geomagnetic model '" + std::string(name) + "' (known: wmm2025, wmm2020)"};
}

core::Result<double> parse_decimal_year(std::string_view text) {
  const std::string date(text);
  int year = 0, month = 0, day = 0;
  const auto digits_at = [&](std::size_t from, std::size_t count) {
    for (std::size_t i = from; i < from + count; ++i) {
      if (date[i] < '0' || date[i] > '9') return false;
    }
    return true;
  };
  if (date.size() == 10 && date[4] == '-' && date[7] == '-' && digits_at(0, 4) && digits_at(5, 2) &&
      digits_at(8, 2) && std::sscanf(date.c_str(), "%4d-%2d-%2d", &year, &month, &day) == 3) {
    auto decimal = core::decimal_year_from_date(year, month, day);
    if (!decimal.ok()) return Status{StatusCode::kInvalidArgument, "no such date '" + date + "'"};
    return decimal;
  }
  double decimal = 0.0;
  if (parse_number(date, decimal)) return decimal;
  return Status{StatusCode::kParseError,
                "date '" + date + "' is neither YYYY-MM-DD nor a decimal year"};
}

}  // namespace mwd::common
