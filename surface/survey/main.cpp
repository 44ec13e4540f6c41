// mwd-survey: the wellbore trajectory from survey stations (CSV on stdin), as CSV or as plots.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/common/csv.hpp"
#include "mwd/common/error_model_file.hpp"
#include "mwd/service/cli_app.hpp"
#ifdef MWD_SURVEY_WITH_LOG_STORE
#include "log_store_commands.hpp"
#endif
#include "msa_command.hpp"
#include "plot_svg.hpp"
#include "png_converter.hpp"
#include "survey_table.hpp"
#include "uncertainty_command.hpp"

namespace {

using namespace mwd;
namespace cs = mwd::core::survey;

constexpr const char* kDescription = R"(Wellbore trajectory by minimum curvature.

Input (stdin): CSV with a header; the columns md, inc and azi (deg) are used, every other column
passes through. Lengths are in the unit of md (--units only picks the DLS course length:
30 m or 100 ft). A row with a bad value, or whose md does not increase, is reported on stderr
with its line number and skipped; the rest continue from the last good station.)";

const std::vector<service::ExitCodeNote> kNotes{
    {service::kExitOk, "the input was usable (even with skipped rows)"},
    {service::kExitFailure, "an output file could not be written, or msa refused the stations"},
    {service::kExitUsage, "or input that is unusable (no header, missing columns)"}};

struct CommonFlags {
  std::string units;
  double vs_azimuth_deg = 0.0;
  std::string tie_on;
  std::string azimuth_north = "true";
  std::string output_north;
  double declination_deg = 0.0;
  double convergence_deg = 0.0;
  double grid_scale_factor = 1.0;
  std::optional<double> dls_course_length;
};

void add_common_flags(CLI::App& command, CommonFlags& flags) {
  command.add_option("--units", flags.units, "m | ft (the unit of md)")->required();
  command
      .add_option("--vs-azimuth", flags.vs_azimuth_deg,
                  "vertical section azimuth, deg, in the output north")
      ->capture_default_str();
  command.add_option("--tie-on", flags.tie_on,
                     "MD,INC,AZI,TVD,N,E: the point the first station is joined to (AZI from "
                     "--azimuth-north like the azi column, N and E in the output frame); "
                     "without it the first station is the origin");
  command
      .add_option("--azimuth-north", flags.azimuth_north,
                  "what the azi column is measured from: magnetic | true | grid")
      ->capture_default_str();
  command.add_option("--output-north", flags.output_north,
                     "the north of the results: magnetic | true | grid (default: as "
                     "--azimuth-north)");
  command
      .add_option("--declination", flags.declination_deg,
                  "deg, east positive: true = magnetic + declination")
      ->capture_default_str();
  command.add_option("--convergence", flags.convergence_deg, "deg: grid = true - convergence")
      ->capture_default_str();
  command
      .add_option("--grid-scale-factor", flags.grid_scale_factor,
                  "grid distance / true distance, applied to north and east offsets (grid "
                  "output only)")
      ->capture_default_str();
  command.add_option("--dls-course-length", flags.dls_course_length,
                     "DLS per this many units of md (default 30 for m, 100 for ft)");
}

// The options the flags describe, or a message.
core::Result<cs::TrajectoryOptions> options_from(const CommonFlags& flags) {
  cs::TrajectoryOptions options;
  auto units = cs::parse_length_unit(flags.units);
  if (!units.ok()) return units.status();
  options.units = *units;
  options.dls_course_length = flags.dls_course_length;
  options.vs_azimuth_deg = flags.vs_azimuth_deg;
  auto station_north = cs::parse_north_kind(flags.azimuth_north);
  if (!station_north.ok()) return station_north.status();
  options.north.station_north = *station_north;
  options.north.output_north = *station_north;
  if (!flags.output_north.empty()) {
    auto output_north = cs::parse_north_kind(flags.output_north);
    if (!output_north.ok()) return output_north.status();
    options.north.output_north = *output_north;
  }
  options.north.declination_deg = flags.declination_deg;
  options.north.convergence_deg = flags.convergence_deg;
  options.north.grid_scale_factor = flags.grid_scale_factor;
  if (!flags.tie_on.empty()) {
    const common::CsvRecord record = common::parse_csv_record(flags.tie_on);
    if (!record.status.ok() || record.fields.size() != 6) {
      return core::Status(
          core::StatusCode::kInvalidArgument,
          "--tie-on needs six numbers MD,INC,AZI,TVD,N,E, got '" + flags.tie_on + "'");
    }
    double values[6];
    for (int i = 0; i < 6; ++i) {
      auto value = common::parse_csv_number(record.fields[i]);
      if (!value.ok()) {
        return core::Status(
            core::StatusCode::kInvalidArgument,
            "--tie-on value " + std::to_string(i + 1) + ": " + value.status().message());
      }
      values[i] = *value;
    }
    options.tie_on = cs::TieOn{values[0], values[1], values[2], values[3], values[4], values[5]};
  }
  if (core::Status status = cs::validate_options(options); !status.ok()) return status;
  return options;
}

// Written beside the target and renamed over it, so that an interrupted run never leaves half a
// drawing under the final name.
bool write_file(const std::string& path, const std::string& text) {
  const std::string partial = path + ".partial";
  std::ofstream file(partial, std::ios::binary);
  file << text;
  file.close();
  if (!file || std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    std::cerr << "mwd-survey: cannot write " << path << "\n";
    return false;
  }
  return true;
}

std::vector<std::string> reserved_columns(const cs::TrajectoryOptions& options) {
  std::vector<std::string> reserved = survey::trajectory_columns(options, true);
  reserved.push_back("status");
  return reserved;
}

int run_trajectory(const cs::TrajectoryOptions& options, bool with_closure, std::istream& in) {
  // Row by row: a survey piped in as it grows comes out as it grows.
  const auto counts = survey::read_survey(
      in, std::cerr, options, reserved_columns(options),
      [&](const std::vector<std::string>& header) {
        std::cout << common::format_csv_row(
                         survey::trajectory_header(header, options, with_closure))
                  << std::endl;
      },
      [&](const survey::SurveyRow& row) {
        std::cout << common::format_csv_row(survey::trajectory_cells(row, options, with_closure))
                  << std::endl;
      });
  if (!counts) return 2;
  return std::cout ? 0 : 1;
}

int run_plot(const cs::TrajectoryOptions& options, const std::string& base,
             const std::string& title, bool no_png) {
  survey::PlotInput input;
  const auto counts = survey::read_survey(
      std::cin, std::cerr, options, {}, [](const std::vector<std::string>&) {},
      [&](const survey::SurveyRow& row) {
        if (row.point) input.points.push_back(*row.point);
      });
  if (!counts) return 2;
  if (input.points.empty()) {
    std::cerr << "mwd-survey: no station to plot\n";
    return 2;
  }
  input.tie_on = options.tie_on;
  input.unit = cs::to_string(options.units);
  input.north_name = cs::to_string(options.north.output_north);
  input.vs_azimuth_deg = options.vs_azimuth_deg;
  input.origin_north = options.origin_north;
  input.origin_east = options.origin_east;
  input.title = title;
  const std::vector<std::pair<std::string, std::string>> drawings{
      {base + "-plan", survey::plan_view_svg(input)},
      {base + "-section", survey::vertical_section_svg(input)}};
  for (const auto& [stem, svg] : drawings) {
    if (!write_file(stem + ".svg", svg)) return 1;
    std::cout << "wrote " << stem << ".svg (" << input.points.size() << " stations)\n";
  }
  if (no_png) return 0;
  const auto converter = survey::find_png_converter();
  if (!converter) {
    std::cout << "no PNG: " << survey::kPngConverter
              << " is not installed (on PATH); the SVG files are the plots\n";
    return 0;
  }
  for (const auto& drawing : drawings) {
    const std::string& stem = drawing.first;
    if (core::Status status = survey::convert_svg_to_png(*converter, stem + ".svg", stem + ".png");
        !status.ok()) {
      std::cerr << "mwd-survey: " << status.message() << "\n";
      return 1;
    }
    std::cout << "wrote " << stem << ".png\n";
  }
  return 0;
}

#ifdef MWD_SURVEY_WITH_LOG_STORE
// --log-store and --tool: a subcommand's stations read from the gateway's log store.
struct StoreSource {
  std::string path;
  std::string tool = "tool-1";
};

void add_store_source(CLI::App& command, StoreSource& source) {
  command.add_option("--log-store", source.path,
                     "read the stations of --tool from the gateway's log store instead of stdin "
                     "(those with a depth, not excluded; --azimuth-north from them)");
  command.add_option("--tool", source.tool, "tool id, with --log-store")->capture_default_str();
}
#endif

struct UncertaintyFlags {
  std::string units;
  std::string azimuth_north = "true";
  double convergence_deg = 0.0;
  std::optional<double> latitude_deg;
  double gravity_ms2 = 9.80665;
  double btotal_nT = 0.0;
  double dip_deg = 0.0;
  double declination_deg = 0.0;
  std::string model;
  std::string model_file;
  double sigma = 1.0;
};

void add_uncertainty_flags(CLI::App& command, UncertaintyFlags& flags) {
  command.add_option("--units", flags.units, "m | ft (the unit of md)")->required();
  command
      .add_option("--azimuth-north", flags.azimuth_north,
                  "what the azi column is measured from: magnetic | true | grid")
      ->capture_default_str();
  command.add_option("--convergence", flags.convergence_deg, "deg: grid = true - convergence")
      ->capture_default_str();
  command.add_option("--latitude-deg", flags.latitude_deg,
                     "site latitude, deg (checked; no MWD term depends on it)");
  command.add_option("--gravity-ms2", flags.gravity_ms2, "reference gravity, m/s^2")
      ->capture_default_str();
  command.add_option("--btotal-nt", flags.btotal_nT, "reference total field, nT")->required();
  command.add_option("--dip-deg", flags.dip_deg, "reference dip, deg")->required();
  command
      .add_option("--declination-deg", flags.declination_deg,
                  "deg, east positive: true = magnetic + declination")
      ->required();
  command
      .add_option("--model", flags.model,
                  "error model: \"MWD Rev4\" | \"MWD Rev5.04\" | \"MWD Rev5.10\" (or one "
                  "of --model-file)")
      ->required();
  command.add_option("--model-file", flags.model_file,
                     "a terms table like deploy/iscwsa/model_terms.csv (default: the installed "
                     "one)");
  command.add_option("--sigma", flags.sigma, "ellipse scale, standard deviations (> 0)")
      ->capture_default_str();
}

// The request the flags describe, or a message.
core::Result<survey::UncertaintyRequest> uncertainty_request_from(const UncertaintyFlags& flags) {
  auto invalid = [](const std::string& message) {
    return core::Status(core::StatusCode::kInvalidArgument, message);
  };
  survey::UncertaintyRequest request;
  auto units = cs::parse_length_unit(flags.units);
  if (!units.ok()) return units.status();
  request.options.units = *units;
  auto north = cs::parse_north_kind(flags.azimuth_north);
  if (!north.ok()) return north.status();
  request.options.north.station_north = *north;
  request.options.north.declination_deg = flags.declination_deg;
  request.options.north.convergence_deg = flags.convergence_deg;
  if (core::Status status = cs::validate_options(request.options); !status.ok()) return status;
  if (flags.latitude_deg && !(std::abs(*flags.latitude_deg) <= 90.0)) {
    return invalid("--latitude-deg must be within [-90, 90]");
  }
  if (!(flags.sigma > 0.0) || !std::isfinite(flags.sigma)) return invalid("--sigma must be > 0");
  request.sigma = flags.sigma;
  request.field = {flags.gravity_ms2, flags.btotal_nT, flags.dip_deg, flags.declination_deg};
  core::Result<std::vector<cs::ErrorModel>> models =
      flags.model_file.empty() ? [] {
        std::istringstream text(survey::installed_error_models_csv());
        return common::read_error_models(text);
      }()
                               : common::load_error_models(flags.model_file);
  if (!models.ok()) return models.status();
  auto model = common::find_error_model(*models, flags.model);
  if (!model.ok()) return model.status();
  request.model = *model;
  return request;
}

struct MsaFlags {
  double btotal_nT = 0.0;
  double dip_deg = 0.0;
  double declination_deg = 0.0;
  std::string azimuth_north = "magnetic";
  bool bias_only = false;
  bool transverse = false;
  double max_correlation = core::MsaOptions{}.max_correlation;
};

void add_msa_flags(CLI::App& command, MsaFlags& flags) {
  command.add_option("--btotal-nt", flags.btotal_nT, "reference total field, nT")->required();
  command.add_option("--dip-deg", flags.dip_deg, "reference dip, deg")->required();
  command
      .add_option("--declination-deg", flags.declination_deg,
                  "deg, east positive: true = magnetic + declination")
      ->capture_default_str();
  command
      .add_option("--azimuth-north", flags.azimuth_north,
                  "north of the azi column and of the azimuths written: magnetic | true")
      ->capture_default_str();
  command.add_flag("--bias-only", flags.bias_only, "estimate the axial bias only, not its scale");
  command.add_flag("--transverse", flags.transverse, "estimate the transverse biases too");
  command
      .add_option("--max-correlation", flags.max_correlation,
                  "refuse when two estimated terms correlate beyond this (0..1)")
      ->capture_default_str();
}

core::Result<survey::MsaRequest> msa_request_from(const MsaFlags& flags) {
  survey::MsaRequest request;
  auto north = cs::parse_north_kind(flags.azimuth_north);
  if (!north.ok()) return north.status();
  if (*north == cs::NorthKind::kGrid) {
    return core::Status(core::StatusCode::kInvalidArgument,
                        "msa --azimuth-north is magnetic or true");
  }
  if (!(flags.max_correlation > 0.0 && flags.max_correlation <= 1.0)) {
    return core::Status(core::StatusCode::kInvalidArgument, "--max-correlation must be in (0, 1]");
  }
  if (!(std::abs(flags.declination_deg) <= 180.0)) {
    return core::Status(core::StatusCode::kInvalidArgument,
                        "--declination-deg must be within [-180, 180]");
  }
  request.azimuth_north = *north;
  request.declination_deg = flags.declination_deg;
  request.reference = {flags.btotal_nT, flags.dip_deg};
  request.options.estimate_axial_scale = !flags.bias_only;
  request.options.estimate_transverse_bias = flags.transverse;
  request.options.max_correlation = flags.max_correlation;
  return request;
}

}  // namespace

int main(int argc, char** argv) {
  service::CliApp cli_app{"mwd-survey", kDescription, kNotes};
  CLI::App& app = cli_app.cli();
  app.require_subcommand(1);

  CommonFlags trajectory_flags;
  bool with_closure = false;
  auto* trajectory = app.add_subcommand(
      "trajectory",
      "CSV out: the input columns, then tvd,north,east,dogleg_deg,dls,vs (then "
      "azi_<north>_deg when --output-north differs, closure_distance,closure_azi_deg with "
      "--closure) and status (ok, or skipped: why)");
  add_common_flags(*trajectory, trajectory_flags);
  trajectory->add_flag("--closure", with_closure, "append closure distance and direction");
#ifdef MWD_SURVEY_WITH_LOG_STORE
  StoreSource trajectory_store;
  add_store_source(*trajectory, trajectory_store);
  survey::LogStoreFlags log_store_flags;
  survey::add_log_store_commands(app, log_store_flags);
#endif

  CommonFlags plot_flags;
  std::string output_base;
  std::string title;
  bool no_png = false;
  auto* plot = app.add_subcommand(
      "plot",
      "SVG plan view and vertical section, BASE-plan.svg and BASE-section.svg, one marker per "
      "station; PNG beside them when rsvg-convert is installed");
  add_common_flags(*plot, plot_flags);
  plot->add_option("-o,--output", output_base, "BASE of the output file names")->required();
  plot->add_option("--title", title, "printed above the plots");
  plot->add_flag("--no-png", no_png, "SVG only, even when a converter is installed");

  UncertaintyFlags uncertainty_flags;
  auto* uncertainty = app.add_subcommand(
      "uncertainty",
      "CSV out: the input columns, then each station's NEV position covariance by an ISCWSA "
      "error model (nn,ee,vv,ne,nv,ev in m^2; the first station is the tie-on), its error "
      "ellipse at --sigma (semi_major_m,semi_minor_m,major_azi_deg,vertical_m) and status");
  add_uncertainty_flags(*uncertainty, uncertainty_flags);
#ifdef MWD_SURVEY_WITH_LOG_STORE
  StoreSource uncertainty_store;
  add_store_source(*uncertainty, uncertainty_store);
#endif

  MsaFlags msa_flags;
  auto* msa = app.add_subcommand(
      "msa",
      "multi-station analysis: the axial magnetometer bias and scale (--transverse: the "
      "transverse biases too) that make the stations' field agree with the reference; CSV out: "
      "the input columns, then azi_raw_deg, azi_msa_deg, total_field_msa_nt, dip_msa_deg, "
      "status; the estimate on stderr; exit 1 when refused");
  add_msa_flags(*msa, msa_flags);
#ifdef MWD_SURVEY_WITH_LOG_STORE
  StoreSource msa_store;
  add_store_source(*msa, msa_store);
#endif

  if (auto code = cli_app.parse(argc, argv)) return *code;
  std::ios::sync_with_stdio(false);
#ifdef MWD_SURVEY_WITH_LOG_STORE
  if (auto status = survey::run_log_store_command(app, log_store_flags, std::cout, std::cerr)) {
    return *status;
  }
  // The subcommand reading the log store, if any: its store, tool, azimuth-north flag.
  struct StoreRead {
    CLI::App* command;
    const StoreSource* source;
    std::string* azimuth_north;
  };
  const StoreRead store_reads[] = {
      {trajectory, &trajectory_store, &trajectory_flags.azimuth_north},
      {uncertainty, &uncertainty_store, &uncertainty_flags.azimuth_north},
      {msa, &msa_store, &msa_flags.azimuth_north}};
  std::istringstream from_store;
  for (const StoreRead& read : store_reads) {
    if (!read.command->parsed() || read.source->path.empty()) continue;
    std::string north;
    auto csv = survey::stations_csv(read.source->path, read.source->tool, false, north);
    if (!csv.ok()) {
      return cli_app.fail(csv.status().code() == core::StatusCode::kInvalidArgument
                              ? service::kExitUsage
                              : service::kExitFailure,
                          csv.status().message());
    }
    if (read.command->count("--azimuth-north") == 0) *read.azimuth_north = north;
    from_store.str(csv.value());
  }
  std::istream& stations_in = from_store.str().empty() ? std::cin : from_store;
#else
  std::istream& stations_in = std::cin;
#endif

  if (msa->parsed()) {
    const auto request = msa_request_from(msa_flags);
    if (!request.ok()) {
      std::cerr << "mwd-survey: " << request.status().message() << "\n";
      return 2;
    }
    return survey::run_msa(*request, stations_in, std::cout, std::cerr);
  }
  if (uncertainty->parsed()) {
    const auto request = uncertainty_request_from(uncertainty_flags);
    if (!request.ok()) {
      std::cerr << "mwd-survey: " << request.status().message() << "\n";
      return 2;
    }
    return survey::run_uncertainty(*request, stations_in, std::cout, std::cerr);
  }

  const bool is_plot = plot->parsed();
  const auto options = options_from(is_plot ? plot_flags : trajectory_flags);
  if (!options.ok()) return cli_app.fail(service::kExitUsage, options.status().message());
  return is_plot ? run_plot(*options, output_base, title, no_png)
                 : run_trajectory(*options, with_closure, stations_in);
}
