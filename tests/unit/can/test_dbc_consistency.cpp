// deploy/can/mwd.dbc and the codec's signal table describe the same frames: a minimal parse of
// the DBC's BO_ and SG_ lines is compared with kSignals and the frame ids of node 1.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/can/frame_codec.hpp"

namespace mwd::can {
namespace {

struct DbcSignal {
  std::uint32_t message_id = 0;
  unsigned start_bit = 0;
  unsigned length = 0;
  bool little_endian = false;
  bool is_signed = false;
  double factor = 0.0;
  double offset = 0.0;
  std::string unit;
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
};

struct Dbc {
  std::vector<DbcMessage> messages;
  std::map<std::string, DbcSignal> signals;
};

// BO_ <id> <name>: <dlc> <node>
// SG_ <name> : <start>|<length>@<1|0><+|-> (<factor>,<offset>) [<min>|<max>] "<unit>" <rx>
Dbc parse_dbc(const std::string& path) {
  Dbc dbc;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::string line;
  std::uint32_t current = 0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "BO_") {
      DbcMessage m;
      std::string name;
      words >> m.id >> name >> m.dlc;
      m.name = name.substr(0, name.find(':'));
      current = m.id;
      dbc.messages.push_back(m);
    } else if (keyword == "SG_") {
      DbcSignal s;
      s.message_id = current;
      std::string name;
      std::string colon;
      std::string layout;
      std::string scale;
      std::string range;
      words >> name >> colon >> layout >> scale >> range >> s.unit;
      EXPECT_EQ(colon, ":") << line;
      const auto bar = layout.find('|');
      const auto at = layout.find('@');
      EXPECT_NE(bar, std::string::npos) << line;
      EXPECT_NE(at, std::string::npos) << line;
      if (bar == std::string::npos || at == std::string::npos || at + 2 >= layout.size()) {
        continue;
      }
      s.start_bit = static_cast<unsigned>(std::stoul(layout.substr(0, bar)));
      s.length = static_cast<unsigned>(std::stoul(layout.substr(bar + 1, at - bar - 1)));
      s.little_endian = layout[at + 1] == '1';
      s.is_signed = layout[at + 2] == '-';
      const auto comma = scale.find(',');
      s.factor = std::strtod(scale.substr(1, comma - 1).c_str(), nullptr);
      s.offset = std::strtod(scale.substr(comma + 1).c_str(), nullptr);
      s.unit = s.unit.substr(1, s.unit.size() - 2);  // strip the quotes
      dbc.signals[name] = s;
    }
  }
  return dbc;
}

class DbcConsistencyTest : public ::testing::Test {
 protected:
  Dbc dbc_ = parse_dbc(MWD_CAN_DBC);
};

TEST_F(DbcConsistencyTest, describes_the_three_frames_of_node_1_with_dlc_8) {
  // GIVEN the DBC file WHEN its messages are read THEN they are the codec's ids for node 1
  ASSERT_EQ(dbc_.messages.size(), kFrameKindCount);
  for (std::size_t k = 0; k < kFrameKindCount; ++k) {
    EXPECT_EQ(dbc_.messages[k].id, frame_id(static_cast<FrameKind>(k), 1));
    EXPECT_EQ(dbc_.messages[k].dlc, kFrameDlc);
  }
}

TEST_F(DbcConsistencyTest, has_every_codec_signal_with_the_same_bits_sign_and_factor) {
  // GIVEN the codec's signal table WHEN each signal is looked up in the DBC THEN all agree
  ASSERT_EQ(dbc_.signals.size(), kSignals.size());
  for (const SignalLayout& s : kSignals) {
    const auto it = dbc_.signals.find(s.name);
    ASSERT_NE(it, dbc_.signals.end()) << s.name;
    const DbcSignal& d = it->second;
    EXPECT_EQ(d.message_id, frame_id(s.frame, 1)) << s.name;
    EXPECT_EQ(d.start_bit, s.start_bit) << s.name;
    EXPECT_EQ(d.length, s.length) << s.name;
    EXPECT_TRUE(d.little_endian) << s.name;
    EXPECT_EQ(d.is_signed, s.is_signed) << s.name;
    EXPECT_DOUBLE_EQ(d.factor, s.factor) << s.name;
    EXPECT_DOUBLE_EQ(d.offset, 0.0) << s.name;
  }
}

TEST_F(DbcConsistencyTest, gives_the_angle_and_temperature_units) {
  EXPECT_EQ(dbc_.signals["AlphaX"].unit, "deg");
  EXPECT_EQ(dbc_.signals["AlphaY"].unit, "deg");
  EXPECT_EQ(dbc_.signals["Temperature"].unit, "degC");
  EXPECT_EQ(dbc_.signals["MagX"].unit, "counts");
}

TEST_F(DbcConsistencyTest, decodes_an_encoded_frame_with_the_dbc_layout) {
  // GIVEN a frame from the encoder WHEN AlphaY is read with the DBC's bits and factor
  CanSample sample;
  sample.alpha_y_deg = -45.5;
  sample.temperature_c = 21.7;
  const auto frames = encode_sample(sample);
  ASSERT_TRUE(frames.ok());
  const auto read = [&](const std::string& name, const CanFrame& f) {
    const DbcSignal& d = dbc_.signals.at(name);
    std::int64_t raw = 0;
    for (unsigned i = 0; i < d.length; ++i) {
      const unsigned bit = d.start_bit + i;
      raw |= static_cast<std::int64_t>((f.data[bit / 8] >> (bit % 8)) & 1) << i;
    }
    if (d.is_signed && (raw >> (d.length - 1)) & 1) raw -= std::int64_t{1} << d.length;
    return static_cast<double>(raw) * d.factor + d.offset;
  };
  // THEN the physical values are the sample's
  EXPECT_NEAR(read("AlphaY", (*frames)[0]), -45.5, 1e-9);
  EXPECT_NEAR(read("Temperature", (*frames)[2]), 21.7, 1e-9);
}

}  // namespace
}  // namespace mwd::can
