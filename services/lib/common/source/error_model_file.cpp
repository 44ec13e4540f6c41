#include "mwd/common/error_model_file.hpp"

#include <algorithm>
#include <fstream>

#include "mwd/common/csv.hpp"

namespace mwd::common {
namespace {

namespace cs = core::survey;

core::Status parse_error(std::size_t line, const std::string& message) {
  return core::Status(core::StatusCode::kParseError,
                      "line " + std::to_string(line) + ": " + message);
}

// Rev 4 spreads the first station's errors over half the first leg like every other station's;
// the Rev 5 workbooks over all of it.
bool first_leg_whole(const std::string& model_name) {
  return model_name != "MWD Rev4";
}

}  // namespace

core::Result<std::vector<cs::ErrorModel>> read_error_models(std::istream& in) {
  CsvReader reader(in);
  auto header = reader.next();
  if (!header || !header->status.ok()) {
    return core::Status(core::StatusCode::kParseError, "no header");
  }
  const std::vector<std::string> wanted{"model_rev", "code",  "wt_fn",
                                        "magnitude", "units", "propagation"};
  std::vector<std::size_t> column;
  for (const auto& name : wanted) {
    const auto it = std::find(header->fields.begin(), header->fields.end(), name);
    if (it == header->fields.end()) return parse_error(header->line_number, "no column " + name);
    column.push_back(static_cast<std::size_t>(it - header->fields.begin()));
  }
  std::vector<cs::ErrorModel> models;
  while (auto record = reader.next()) {
    if (!record->status.ok()) return parse_error(record->line_number, record->status.message());
    if (record->fields.size() != header->fields.size()) {
      return parse_error(record->line_number, "expected " + std::to_string(header->fields.size()) +
                                                  " fields, got " +
                                                  std::to_string(record->fields.size()));
    }
    auto field = [&](std::size_t i) { return record->fields[column[i]]; };
    cs::ErrorTerm term;
    term.code = field(1);
    term.weighting = field(2);
    if (term.code.empty()) return parse_error(record->line_number, "empty code");
    if (!cs::is_known_weighting(term.weighting)) {
      return parse_error(
          record->line_number,
          "term " + term.code + ": unknown weighting function '" + term.weighting + "'");
    }
    auto value = parse_csv_number(field(3));
    if (!value.ok()) {
      return parse_error(record->line_number,
                         "term " + term.code + " magnitude: " + value.status().message());
    }
    auto magnitude = cs::magnitude_in_model_units(*value, field(4));
    if (!magnitude.ok()) {
      return parse_error(record->line_number,
                         "term " + term.code + ": " + magnitude.status().message());
    }
    term.magnitude = *magnitude;
    auto propagation = cs::parse_error_propagation(field(5));
    if (!propagation.ok()) {
      return parse_error(record->line_number,
                         "term " + term.code + ": " + propagation.status().message());
    }
    term.propagation = *propagation;
    const std::string name = field(0);
    auto model = std::find_if(models.begin(), models.end(),
                              [&](const cs::ErrorModel& m) { return m.name == name; });
    if (model == models.end()) {
      models.push_back(cs::ErrorModel{name, {}, first_leg_whole(name)});
      model = models.end() - 1;
    }
    for (const auto& existing : model->terms) {
      if (existing.code == term.code) {
        return parse_error(record->line_number, "term " + term.code + " twice in " + name);
      }
    }
    model->terms.push_back(std::move(term));
  }
  if (models.empty()) return core::Status(core::StatusCode::kParseError, "no term");
  return models;
}

core::Result<std::vector<cs::ErrorModel>> load_error_models(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return core::Status(core::StatusCode::kIoError, "cannot read " + path);
  auto models = read_error_models(file);
  if (!models.ok()) {
    return core::Status(models.status().code(), path + ": " + models.status().message());
  }
  return models;
}

core::Result<cs::ErrorModel> find_error_model(const std::vector<cs::ErrorModel>& models,
                                              const std::string& name) {
  std::string names;
  for (const auto& model : models) {
    if (model.name == name) return model;
    names += (names.empty() ? "" : ", ") + ("\"" + model.name + "\"");
  }
  return core::Status(core::StatusCode::kInvalidArgument,
                      "unknown error model \"" + name + "\" (known: " + names + ")");
}

}  // namespace mwd::common
