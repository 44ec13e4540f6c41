// mwd-survey as a real process: survey CSV on stdin, trajectory CSV or SVG files out,
// diagnostics with line numbers on stderr.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/core/survey/trajectory.hpp"
#include "mwd/test/csv_table.hpp"
#include "mwd/test/process.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd {
namespace {

using Table = mwd::test::CsvTable;
using mwd::test::parse_csv;

std::string read_text(const std::string& path) {
  return test::read_text_file(path);
}

// A reference file with its first three columns renamed md,inc,azi, as the tool expects.
std::string reference_as_input(const std::string& file) {
  const std::string text = read_text(std::string(MWD_REFS_DIR) + "/mwd/" + file);
  const std::size_t end_of_header = text.find('\n');
  std::string header = text.substr(0, end_of_header);
  for (int i = 0, pos = 0; i < 3; ++i) {
    const std::size_t comma = header.find(',', pos);
    const std::string name = i == 0 ? "md" : i == 1 ? "inc" : "azi";
    header.replace(pos, comma - pos, name);
    pos = static_cast<int>(pos + name.size() + 1);
  }
  return header + text.substr(end_of_header);
}

test::ProcessResult survey(const std::vector<std::string>& args, const std::string& input) {
  std::vector<std::string> argv{MWD_SURVEY_BIN};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::run_process(argv, input);
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + 1)) {
    ++n;
  }
  return n;
}

// Well-formed XML in the subset SVG output uses: every element closed in order, quoted
// attributes, a declaration and no text outside the root. Returns what is wrong, or "".
std::string xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t roots = 0;
  for (std::size_t pos = 0; pos < xml.size();) {
    if (xml[pos] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(xml[pos]))) {
        return "text outside the root at " + std::to_string(pos);
      }
      ++pos;
      continue;
    }
    if (xml.compare(pos, 2, "<?") == 0) {
      const std::size_t end = xml.find("?>", pos);
      if (end == std::string::npos) return "unterminated declaration";
      pos = end + 2;
      continue;
    }
    std::size_t end = pos + 1;
    char quote = 0;
    while (end < xml.size() && (quote || xml[end] != '>')) {
      if (quote && xml[end] == quote) {
        quote = 0;
      } else if (!quote && (xml[end] == '"' || xml[end] == '\'')) {
        quote = xml[end];
      } else if (!quote && xml[end] == '<') {
        return "'<' inside a tag at " + std::to_string(end);
      }
      ++end;
    }
    if (end >= xml.size()) return "unterminated tag";
    std::string tag = xml.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (name.empty()) return "empty tag name";
    if (open.empty() && ++roots > 1) return "more than one root element";
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  return roots == 1 ? "" : "no root element";
}

using test::TempDir;

// Sets PATH for the children started while it lives.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    if (const char* old = getenv("PATH")) old_ = old;
    setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

// True when an executable of that name is in one of PATH's directories.
bool on_path(const std::string& name) {
  const char* path = getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && access((dir + "/" + name).c_str(), X_OK) == 0) return true;
  }
  return false;
}

class MwdSurveyTest : public ::testing::Test {};

TEST_F(MwdSurveyTest, reproduces_the_vendor_report_through_the_command_line) {
  // GIVEN the vendor wellpath report as survey CSV
  const std::string input = reference_as_input("vendor_wellpath_report_302az.csv");
  // WHEN mwd-survey computes the trajectory with the section on 302.38 deg
  const auto result = survey({"trajectory", "--units", "m", "--vs-azimuth", "302.38"}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN the input columns come first, then the trajectory's, then the status
  const std::vector<std::string> expected_header{"md",
                                                 "inc",
                                                 "azi",
                                                 "tvd_m",
                                                 "north_m",
                                                 "east_m",
                                                 "dls_deg_per_30m",
                                                 "vs_m_az302.38",
                                                 "trusted",
                                                 "tvd",
                                                 "north",
                                                 "east",
                                                 "dogleg_deg",
                                                 "dls",
                                                 "vs",
                                                 "status"};
  EXPECT_EQ(out.header, expected_header);
  ASSERT_EQ(out.rows.size(), 80U);
  // AND every trusted row matches the published values
  for (std::size_t r = 0; r < out.rows.size(); ++r) {
    EXPECT_EQ(out.cell(r, "status"), "ok");
    if (out.cell(r, "trusted") != "yes") continue;
    EXPECT_NEAR(out.number(r, "tvd"), out.number(r, "tvd_m"), 0.05) << "row " << r;
    EXPECT_NEAR(out.number(r, "north"), out.number(r, "north_m"), 0.05) << "row " << r;
    EXPECT_NEAR(out.number(r, "east"), out.number(r, "east_m"), 0.05) << "row " << r;
    EXPECT_NEAR(out.number(r, "vs"), out.number(r, "vs_m_az302.38"), 0.05) << "row " << r;
    EXPECT_NEAR(out.number(r, "dls"), out.number(r, "dls_deg_per_30m"), 0.011) << "row " << r;
  }
  // AND with no tie-on and a first station at md 0 nothing is said about the origin
  EXPECT_EQ(result.err, "");
}

TEST_F(MwdSurveyTest, reports_bad_rows_with_their_line_numbers_and_skips_them) {
  // GIVEN a survey with a decreasing md, a non-number, an inclination out of range and a
  // NaN azimuth between good stations
  const std::string input =
      "md,inc,azi\n"
      "0,0,0\n"       // line 2
      "300,10,45\n"   // line 3
      "250,11,45\n"   // line 4: md does not increase
      "400,abc,45\n"  // line 5
      "500,181,45\n"  // line 6
      "550,12,nan\n"  // line 7
      "600,20,50\n";  // line 8
  // WHEN it is computed
  const auto result = survey({"trajectory", "--units", "m"}, input);
  // THEN each bad row is named on stderr with its line number
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("line 4: station md 250 does not increase (previous md 300)"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("line 5: inc: not a number"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line 6: station inclination 181 deg is outside [0, 180]"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("line 7: station azimuth is not a number"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("4 of 7 station(s) skipped"), std::string::npos) << result.err;
  EXPECT_EQ(count(result.err, "station skipped"), 4U);
  // AND the output keeps every row, says which were skipped, and leaves their values empty
  const Table out = parse_csv(result.out);
  ASSERT_EQ(out.rows.size(), 7U);
  for (std::size_t r : {2U, 3U, 4U, 5U}) {
    EXPECT_EQ(out.cell(r, "status").rfind("skipped: ", 0), 0U) << out.cell(r, "status");
    EXPECT_EQ(out.cell(r, "tvd"), "");
    EXPECT_EQ(out.cell(r, "dls"), "");
  }
  // AND the last station is joined to the last good one (md 300), as if the bad ones were not
  // there
  const auto reference =
      core::survey::compute_trajectory({{0, 0, 0}, {300, 10, 45}, {600, 20, 50}}, {});
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(out.cell(6, "status"), "ok");
  EXPECT_NEAR(out.number(6, "tvd"), reference->at(2).tvd, 1e-6);
  EXPECT_NEAR(out.number(6, "north"), reference->at(2).north, 1e-6);
  EXPECT_NEAR(out.number(6, "east"), reference->at(2).east, 1e-6);
  EXPECT_NEAR(out.number(6, "dogleg_deg"), reference->at(2).dogleg_deg, 1e-6);
}

TEST_F(MwdSurveyTest, passes_through_quoted_columns_with_commas_quotes_and_line_breaks) {
  // GIVEN extra columns before and after the used ones, quoted, with a comma, a quote and a
  // line break inside
  const std::string input =
      "name,md,remark,inc,azi\n"
      "\"tie, top\",0,\"say \"\"hi\"\"\",0,0\n"
      "b,30,\"two\nlines\",3,90\n"
      "c,60,plain,6,90\n";
  // WHEN computed
  const auto result = survey({"trajectory", "--units", "m"}, input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN the cells come back unchanged, in their columns
  ASSERT_EQ(out.rows.size(), 3U);
  EXPECT_EQ(out.cell(0, "name"), "tie, top");
  EXPECT_EQ(out.cell(0, "remark"), "say \"hi\"");
  EXPECT_EQ(out.cell(1, "remark"), "two\nlines");
  EXPECT_EQ(out.cell(2, "remark"), "plain");
  // AND the values are computed from md, inc, azi wherever they sit: 3 deg/30 m to the east
  EXPECT_NEAR(out.number(2, "dls"), 3.0, 1e-6);
  const double radius = 30.0 / (3.0 * M_PI / 180.0);
  EXPECT_NEAR(out.number(2, "east"), radius * (1 - std::cos(6.0 * M_PI / 180.0)), 1e-6);
  EXPECT_NEAR(out.number(2, "north"), 0.0, 1e-6);
}

TEST_F(MwdSurveyTest, joins_a_sidetrack_to_the_tie_on_given_on_the_command_line) {
  // GIVEN the ISCWSA sidetrack (offset 10) without its kick-off row
  std::string input = reference_as_input("iscwsa_clearance_offset10.csv");
  const std::size_t first_row = input.find('\n') + 1;
  input.erase(first_row, input.find('\n', first_row) + 1 - first_row);
  // WHEN computed from the kick-off point at MD 900 (vertical, TVD 900, N 0, E 0)
  const auto result = survey(
      {"trajectory", "--units", "m", "--azimuth-north", "grid", "--tie-on", "900,0,180,900,0,0"},
      input);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN every station is on the published path within 6 mm
  ASSERT_EQ(out.rows.size(), 51U);
  for (std::size_t r = 0; r < out.rows.size(); ++r) {
    EXPECT_NEAR(out.number(r, "tvd"), out.number(r, "tvd_m"), 0.006) << "row " << r;
    EXPECT_NEAR(out.number(r, "north"), out.number(r, "north_m"), 0.006) << "row " << r;
    EXPECT_NEAR(out.number(r, "east"), out.number(r, "east_m"), 0.006) << "row " << r;
  }
}

TEST_F(MwdSurveyTest, says_positions_are_relative_when_there_is_no_tie_on) {
  const auto result = survey({"trajectory", "--units", "ft"}, "md,inc,azi\n500,1,0\n600,2,0\n");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("no tie-on: positions are relative to the first station (md 500)"),
            std::string::npos)
      << result.err;
  const Table out = parse_csv(result.out);
  EXPECT_EQ(out.cell(0, "tvd"), "0.000000");
  EXPECT_NEAR(out.number(1, "dls"), 1.0, 1e-6);  // per 100 ft
}

TEST_F(MwdSurveyTest, converts_magnetic_azimuths_and_appends_grid_azimuth_and_closure) {
  // GIVEN magnetic azimuths, declination +6 and convergence +1 (grid = magnetic + 5)
  const auto result =
      survey({"trajectory", "--units", "m", "--azimuth-north", "magnetic", "--output-north", "grid",
              "--declination", "6", "--convergence", "1", "--closure"},
             "md,inc,azi\n0,90,85\n100,90,85\n");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Table out = parse_csv(result.out);
  // THEN the grid azimuth and the closure are appended and the hole runs due grid east
  EXPECT_EQ(out.header.back(), "status");
  EXPECT_NEAR(out.number(1, "azi_grid_deg"), 90.0, 1e-6);
  EXPECT_NEAR(out.number(1, "east"), 100.0, 1e-6);
  EXPECT_NEAR(out.number(1, "north"), 0.0, 1e-6);
  EXPECT_NEAR(out.number(1, "closure_distance"), 100.0, 1e-6);
  EXPECT_NEAR(out.number(1, "closure_azi_deg"), 90.0, 1e-6);
  EXPECT_EQ(out.cell(0, "closure_azi_deg"), "");  // no direction at the origin
}

TEST_F(MwdSurveyTest, refuses_unusable_input_and_bad_flags_with_exit_status_2) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"trajectory", "--units", "m"}, "depth,inc,azi\n0,0,0\n"},
      {{"trajectory", "--units", "m"}, ""},
      {{"trajectory", "--units", "m"}, "md,inc,azi,tvd\n0,0,0,0\n"},
      {{"trajectory", "--units", "yd"}, "md,inc,azi\n0,0,0\n"},
      {{"trajectory", "--units", "m", "--tie-on", "0,0,0"}, "md,inc,azi\n0,0,0\n"},
      {{"trajectory", "--units", "m", "--tie-on", "0,200,0,0,0,0"}, "md,inc,azi\n10,0,0\n"},
      {{"trajectory", "--units", "m", "--grid-scale-factor", "0.9996"}, "md,inc,azi\n0,0,0\n"},
      {{"trajectory", "--units", "m", "--azimuth-north", "north"}, "md,inc,azi\n0,0,0\n"},
  };
  for (const auto& [args, input] : cases) {
    const auto result = survey(args, input);
    EXPECT_EQ(result.exit_code, 2) << args.back() << " / " << input;
    EXPECT_EQ(result.err.rfind("mwd-survey: ", 0), 0U) << result.err;
    EXPECT_EQ(result.out, "");
  }
  // a missing --units is refused by the flag parser
  EXPECT_NE(survey({"trajectory"}, "md,inc,azi\n0,0,0\n").exit_code, 0);
}

TEST_F(MwdSurveyTest, prints_help_and_version) {
  const auto version = survey({"--version"}, "");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("mwd-survey ", 0), 0U);
  const auto help = survey({"trajectory", "--help"}, "");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--vs-azimuth"), std::string::npos);
  EXPECT_NE(help.out.find("--tie-on"), std::string::npos);
}

TEST_F(MwdSurveyTest, plot_writes_valid_svg_with_one_marker_per_station) {
  // GIVEN the vendor report with one bad row added, and no PNG converter on PATH
  TempDir dir;
  std::string input = reference_as_input("vendor_wellpath_report_302az.csv");
  input += "10,1,1,,,,,,no\n";  // md does not increase: skipped, not drawn
  const ScopedPath no_converter(dir.path());
  // WHEN it is plotted
  const std::string base = dir.path() + "/well";
  const auto result = survey(
      {"plot", "--units", "m", "--vs-azimuth", "302.38", "-o", base, "--title", "A & B"}, input);
  // THEN both views are well-formed SVG with one station marker per accepted station
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.err.find("line 82: "), std::string::npos) << result.err;
  for (const char* view : {"-plan.svg", "-section.svg"}) {
    const std::string svg = read_text(base + view);
    ASSERT_FALSE(svg.empty()) << view;
    EXPECT_EQ(xml_problem(svg), "") << view;
    EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
    EXPECT_EQ(count(svg, "<circle class=\"station\""), 80U) << view;
    EXPECT_NE(svg.find("<title>md 2267</title>"), std::string::npos) << view;
    EXPECT_NE(svg.find("A &amp; B"), std::string::npos) << view;
  }
  // AND it says there is no PNG, without failing
  EXPECT_NE(result.out.find("no PNG: rsvg-convert is not installed"), std::string::npos)
      << result.out;
  EXPECT_FALSE(std::filesystem::exists(base + "-plan.png"));
}

TEST_F(MwdSurveyTest, plot_runs_the_png_converter_found_on_path) {
  // GIVEN an rsvg-convert on PATH that records its arguments in the file it is told to write
  TempDir dir;
  const std::string stub = dir.path() + "/rsvg-convert";
  {
    std::ofstream script(stub);
    script << "#!/bin/sh\n"
              "# rsvg-convert -f png -o OUT IN\n"
              "[ \"$1\" = -f ] && [ \"$2\" = png ] && [ \"$3\" = -o ] || exit 3\n"
              "[ -s \"$5\" ] || exit 4\n"
              "echo \"converted $5\" > \"$4\"\n";
  }
  ASSERT_EQ(chmod(stub.c_str(), 0755), 0);
  const ScopedPath with_converter(dir.path());
  // WHEN a survey is plotted
  const std::string base = dir.path() + "/well";
  const auto result =
      survey({"plot", "--units", "m", "-o", base}, "md,inc,azi\n0,0,0\n300,10,45\n600,20,50\n");
  // THEN the converter ran once per view on that view's SVG
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(read_text(base + "-plan.png"), "converted " + base + "-plan.svg\n");
  EXPECT_EQ(read_text(base + "-section.png"), "converted " + base + "-section.svg\n");
  EXPECT_NE(result.out.find("wrote " + base + "-section.png"), std::string::npos) << result.out;
}

TEST_F(MwdSurveyTest, plot_fails_when_the_png_converter_fails) {
  TempDir dir;
  const std::string stub = dir.path() + "/rsvg-convert";
  {
    std::ofstream script(stub);
    script << "#!/bin/sh\nexit 1\n";
  }
  ASSERT_EQ(chmod(stub.c_str(), 0755), 0);
  const ScopedPath with_converter(dir.path());
  const auto result = survey({"plot", "--units", "m", "-o", dir.path() + "/well"},
                             "md,inc,azi\n0,0,0\n300,10,45\n");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("rsvg-convert failed"), std::string::npos) << result.err;
}

TEST_F(MwdSurveyTest, plot_refuses_a_survey_without_a_good_station) {
  // GIVEN only bad stations
  TempDir dir;
  const std::string base = dir.path() + "/well";
  const auto result = survey({"plot", "--units", "m", "-o", base}, "md,inc,azi\n0,nan,0\n");
  // THEN nothing is drawn and the exit status says the input was unusable
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("line 2: station inclination is not a number"), std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("no station to plot"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(base + "-plan.svg"));
}

TEST_F(MwdSurveyTest, plot_makes_real_png_files_when_rsvg_convert_is_installed) {
  if (!on_path("rsvg-convert")) GTEST_SKIP() << "rsvg-convert is not installed";
  TempDir dir;
  const std::string base = dir.path() + "/well";
  const auto result =
      survey({"plot", "--units", "m", "-o", base}, reference_as_input("iscwsa_clearance_ref.csv"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* view : {"-plan.png", "-section.png"}) {
    const std::string png = read_text(base + view);
    ASSERT_GT(png.size(), 8U) << view;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << view;
  }
}

}  // namespace
}  // namespace mwd
