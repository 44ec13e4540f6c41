// WITS level 0 records: the bytes on the wire, and the survey, live toolface and heartbeat
// records read back by an independent decoder (a regular expression per line, as a receiver
// would parse them).

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include "mwd/wits/wits_records.hpp"

namespace mwd::wits {
namespace {

// Decodes one WITS0 stream into records of item id -> value text. Fails the test on any line
// that is not "&&", "!!" or 4 digits followed by a value, and on a record left open.
std::vector<std::map<std::string, std::string>> decode(const std::string& stream) {
  static const std::regex kItem(R"(^(\d{4})(.*)$)");
  std::vector<std::map<std::string, std::string>> records;
  std::istringstream in(stream);
  std::string line;
  bool open = false;
  while (std::getline(in, line)) {
    EXPECT_FALSE(line.empty()) << "empty line";
    EXPECT_EQ(line.back(), '\r') << "line without CR LF: " << line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "&&") {
      EXPECT_FALSE(open) << "record opened twice";
      open = true;
      records.emplace_back();
      continue;
    }
    if (line == "!!") {
      EXPECT_TRUE(open) << "record closed without being opened";
      open = false;
      continue;
    }
    std::smatch match;
    EXPECT_TRUE(open) << "item outside a record: " << line;
    EXPECT_TRUE(std::regex_match(line, match, kItem)) << "not an item line: " << line;
    if (open && match.size() == 3) records.back()[match[1].str()] = match[2].str();
  }
  EXPECT_FALSE(open) << "record left open";
  return records;
}

class Wits0Test : public ::testing::Test {};

TEST_F(Wits0Test, a_record_is_framed_by_ampersands_and_bangs_with_crlf_lines) {
  auto inc = numeric_item({7, 13}, 30.0, 2);
  auto az = numeric_item({7, 15}, 89.4, 2);
  ASSERT_TRUE(inc.ok() && az.ok());
  auto record = encode_record({inc.value(), az.value()});
  ASSERT_TRUE(record.ok());
  EXPECT_EQ(record.value(), "&&\r\n071330.00\r\n071589.40\r\n!!\r\n");
}

TEST_F(Wits0Test, item_ids_are_record_and_item_numbers) {
  EXPECT_EQ(item_id_text({7, 8}), "0708");
  EXPECT_EQ(item_id_text({12, 99}), "1299");
  auto id = parse_item_id("0720");
  ASSERT_TRUE(id.ok());
  EXPECT_EQ(id.value().record, 7);
  EXPECT_EQ(id.value().item, 20);
  auto number = item_id_from_number(716);
  ASSERT_TRUE(number.ok());
  EXPECT_EQ(item_id_text(number.value()), "0716");
  for (const char* bad : {"713", "07130", "07a3", "0013", "0700"}) {
    EXPECT_FALSE(parse_item_id(bad).ok()) << bad;
  }
  for (int bad : {0, 13, 100, 700, 10000}) EXPECT_FALSE(item_id_from_number(bad).ok()) << bad;
}

TEST_F(Wits0Test, numbers_are_fixed_point_and_never_nan) {
  EXPECT_EQ(numeric_item({7, 19}, -12.345, 2).value().value, "-12.35");
  EXPECT_EQ(numeric_item({7, 19}, -0.001, 2).value().value, "0.00");
  EXPECT_EQ(numeric_item({7, 8}, 3650.4, 1).value().value, "3650.4");
  EXPECT_EQ(numeric_item({7, 8}, 1e6, 0).value().value, "1000000");
  EXPECT_FALSE(numeric_item({7, 8}, std::nan(""), 2).ok());
  EXPECT_FALSE(numeric_item({7, 8}, HUGE_VAL, 2).ok());
  EXPECT_FALSE(text_item({1, 1}, "well\r\n0713 99").ok());
  EXPECT_FALSE(text_item({1, 1}, "a&&b").ok());
  EXPECT_FALSE(encode_record({}).ok());
}

TEST_F(Wits0Test, survey_record_reads_back_item_by_item) {
  SurveyValues v;
  v.measured_depth = 1523.42;
  v.vertical_depth = 1498.1;
  v.inclination_deg = 30.0;
  v.azimuth_deg = 89.4;
  v.magnetic_toolface_deg = 221.5;
  v.gravity_toolface_deg = 132.1;
  v.north = -12.5;
  v.east = 301.07;
  v.dogleg_severity = 2.96;
  auto record = survey_record(v, ItemMap{});
  ASSERT_TRUE(record.ok()) << record.status().message();
  const auto records = decode(record.value());
  ASSERT_EQ(records.size(), 1u);
  const std::map<std::string, std::string> expected{
      {"0708", "1523.42"}, {"0709", "1498.10"}, {"0713", "30.00"},
      {"0715", "89.40"},   {"0716", "221.50"},  {"0717", "132.10"},
      {"0718", "-12.50"},  {"0719", "301.07"},  {"0720", "2.96"}};
  EXPECT_EQ(records[0], expected);
}

TEST_F(Wits0Test, unknown_values_and_unmapped_items_are_left_out) {
  SurveyValues v;  // no depth yet: position items unknown
  v.inclination_deg = 0.0;
  v.azimuth_deg = kUnknown;  // vertical: azimuth undefined
  v.magnetic_toolface_deg = 45.0;
  ItemMap map;
  map.survey_magnetic_toolface = ItemId{7, 22};  // this site reads it from a spare
  map.survey_gravity_toolface.reset();
  auto record = survey_record(v, map);
  ASSERT_TRUE(record.ok());
  const auto records = decode(record.value());
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0], (std::map<std::string, std::string>{{"0713", "0.00"}, {"0722", "45.00"}}));
  EXPECT_FALSE(survey_record(SurveyValues{}, map).ok());  // nothing to say
}

TEST_F(Wits0Test, live_toolface_goes_to_the_item_of_its_kind) {
  ItemMap map;
  auto gravity = live_toolface_record(132.1, 0, map);
  auto magnetic = live_toolface_record(221.5, 1, map, {1});
  ASSERT_TRUE(gravity.ok() && magnetic.ok());
  const auto records = decode(gravity.value() + magnetic.value());
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0], (std::map<std::string, std::string>{{"0717", "132.10"}}));
  EXPECT_EQ(records[1], (std::map<std::string, std::string>{{"0716", "221.5"}}));
  EXPECT_FALSE(live_toolface_record(std::nan(""), 0, map).ok());
}

TEST_F(Wits0Test, heartbeat_is_a_record_with_the_well_identifier) {
  auto beat = heartbeat_record(ItemMap{}, "WELL-7");
  ASSERT_TRUE(beat.ok());
  const auto records = decode(beat.value());
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0], (std::map<std::string, std::string>{{"0101", "WELL-7"}}));
}

}  // namespace
}  // namespace mwd::wits
