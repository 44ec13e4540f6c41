// Streaming reassembly of samples from CAN frames: complete samples only, never frames of two
// sequences joined, and every frame that is not used counted under its reason.

#include "mwd/can/reassembler.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mwd::can {
namespace {

CanSample sample_of(std::uint8_t node, std::uint64_t sequence) {
  CanSample s;
  s.node_id = node;
  s.sequence = sequence;
  // Values derived from the sequence so a sample joined from two sequences is visible.
  const auto v = static_cast<std::int32_t>(sequence % 1000);
  s.alpha_x_deg = 0.025 * v;
  s.alpha_y_deg = -0.025 * v;
  s.inclinometer_status = static_cast<std::uint16_t>(v);
  s.mag_counts = {v, -v, v + 1};
  s.gain_code = static_cast<std::uint8_t>(sequence % 8);
  s.temperature_c = 0.1 * v;
  s.magnetometer_status = static_cast<std::uint16_t>(v + 2);
  return s;
}

std::array<CanFrame, kFrameKindCount> frames_of(std::uint8_t node, std::uint64_t sequence) {
  const auto frames = encode_sample(sample_of(node, sequence));
  EXPECT_TRUE(frames.ok()) << frames.status().message();
  return *frames;
}

// Checks that a sample carries the values of exactly one sequence (see sample_of).
void expect_consistent(const CanSample& s, std::uint8_t node, std::uint64_t sequence) {
  const CanSample e = sample_of(node, sequence);
  EXPECT_EQ(s.node_id, node);
  EXPECT_EQ(s.sequence, sequence);
  EXPECT_DOUBLE_EQ(s.alpha_x_deg, e.alpha_x_deg);
  EXPECT_DOUBLE_EQ(s.alpha_y_deg, e.alpha_y_deg);
  EXPECT_EQ(s.inclinometer_status, e.inclinometer_status);
  EXPECT_EQ(s.mag_counts, e.mag_counts);
  EXPECT_EQ(s.gain_code, e.gain_code);
  ASSERT_TRUE(s.temperature_c.has_value());
  EXPECT_NEAR(*s.temperature_c, *e.temperature_c, 1e-9);
  EXPECT_EQ(s.magnetometer_status, e.magnetometer_status);
}

class ReassemblerTest : public ::testing::Test {
 protected:
  Reassembler make(std::vector<std::uint8_t> nodes = {1}, std::uint32_t window = 2) {
    auto r = Reassembler::create({std::move(nodes), window});
    EXPECT_TRUE(r.ok()) << r.status().message();
    return std::move(r).value();
  }

  // Pushes frames in order, collecting the emitted samples.
  static std::vector<CanSample> push_all(Reassembler& r, const std::vector<CanFrame>& frames) {
    std::vector<CanSample> out;
    for (const CanFrame& f : frames) {
      if (auto s = r.push(f)) out.push_back(*s);
    }
    return out;
  }

  static void append(std::vector<CanFrame>& to, const std::array<CanFrame, 3>& frames) {
    to.insert(to.end(), frames.begin(), frames.end());
  }
};

TEST_F(ReassemblerTest, emits_each_sample_when_its_third_frame_arrives) {
  // GIVEN node 1 and three samples in order
  Reassembler r = make();
  const auto f0 = frames_of(1, 0);
  // WHEN the frames are pushed one by one THEN only the third frame completes the sample
  EXPECT_FALSE(r.push(f0[0]).has_value());
  EXPECT_FALSE(r.push(f0[1]).has_value());
  const auto s0 = r.push(f0[2]);
  ASSERT_TRUE(s0.has_value());
  expect_consistent(*s0, 1, 0);
  std::vector<CanFrame> rest;
  append(rest, frames_of(1, 1));
  append(rest, frames_of(1, 2));
  const auto out = push_all(r, rest);
  ASSERT_EQ(out.size(), 2u);
  expect_consistent(out[0], 1, 1);
  expect_consistent(out[1], 1, 2);
  EXPECT_EQ(r.counters().samples_emitted, 3u);
  EXPECT_EQ(r.counters().frames_received, 9u);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 0u);
}

TEST_F(ReassemblerTest, drops_and_counts_a_sample_with_a_missing_frame_and_keeps_the_next) {
  // GIVEN sample 10 without its magnetometer frame, then samples 11 and 12 complete
  Reassembler r = make();
  const auto f10 = frames_of(1, 10);
  std::vector<CanFrame> frames{f10[0], f10[2]};
  append(frames, frames_of(1, 11));
  append(frames, frames_of(1, 12));
  // WHEN pushed
  const auto out = push_all(r, frames);
  // THEN 11 and 12 come out intact, 10 is dropped and counted, nothing is joined
  ASSERT_EQ(out.size(), 2u);
  expect_consistent(out[0], 1, 11);
  expect_consistent(out[1], 1, 12);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 1u);
  // AND a late magnetometer frame of 10 is counted as late, not joined
  EXPECT_FALSE(r.push(f10[1]).has_value());
  EXPECT_EQ(r.counters().late_frames, 1u);
}

TEST_F(ReassemblerTest, drops_an_incomplete_sample_that_falls_out_of_the_reorder_window) {
  // GIVEN window 2 and only the inclinometer frame of sample 0
  Reassembler r = make({1}, 2);
  EXPECT_FALSE(r.push(frames_of(1, 0)[0]).has_value());
  // WHEN the first frame of sample 1 arrives THEN sample 0 is still open
  EXPECT_FALSE(r.push(frames_of(1, 1)[0]).has_value());
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 0u);
  // WHEN the first frame of sample 2 arrives THEN sample 0 is out of the window and dropped
  EXPECT_FALSE(r.push(frames_of(1, 2)[0]).has_value());
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 1u);
}

TEST_F(ReassemblerTest, counts_duplicate_frames_and_emits_the_sample_once) {
  // GIVEN sample 3 with its inclinometer frame sent twice, and its status frame repeated after
  Reassembler r = make();
  const auto f = frames_of(1, 3);
  const auto out = push_all(r, {f[0], f[0], f[1], f[2], f[2]});
  // THEN one sample, two duplicates counted
  ASSERT_EQ(out.size(), 1u);
  expect_consistent(out[0], 1, 3);
  EXPECT_EQ(r.counters().duplicate_frames, 2u);
  EXPECT_EQ(r.counters().late_frames, 0u);
}

TEST_F(ReassemblerTest, assembles_frames_reordered_within_the_window) {
  // GIVEN frames of samples 4 and 5 interleaved: 4 inc, 5 inc, 5 mag, 4 mag, 4 sta, 5 sta
  Reassembler r = make();
  const auto a = frames_of(1, 4);
  const auto b = frames_of(1, 5);
  const auto out = push_all(r, {a[0], b[0], b[1], a[1], a[2], b[2]});
  // THEN both samples come out whole and in order; two frames arrived after a newer sequence
  ASSERT_EQ(out.size(), 2u);
  expect_consistent(out[0], 1, 4);
  expect_consistent(out[1], 1, 5);
  EXPECT_EQ(r.counters().out_of_order_frames, 2u);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 0u);
}

TEST_F(ReassemblerTest, never_emits_an_older_sample_after_a_newer_one) {
  // GIVEN sample 6 missing its status frame until sample 7 has completed
  Reassembler r = make();
  const auto a = frames_of(1, 6);
  std::vector<CanFrame> frames{a[0], a[1]};
  append(frames, frames_of(1, 7));
  frames.push_back(a[2]);
  const auto out = push_all(r, frames);
  // THEN only 7 is emitted; 6 is dropped and its late frame counted
  ASSERT_EQ(out.size(), 1u);
  expect_consistent(out[0], 1, 7);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 1u);
  EXPECT_EQ(r.counters().late_frames, 1u);
}

TEST_F(ReassemblerTest, extends_the_sequence_across_the_16_bit_wrap) {
  // GIVEN samples 65534, 65535, 65536, 65537 (wire sequences 65534, 65535, 0, 1)
  Reassembler r = make();
  std::vector<CanFrame> frames;
  for (std::uint64_t s = 65534; s <= 65537; ++s) append(frames, frames_of(1, s));
  // WHEN pushed
  const auto out = push_all(r, frames);
  // THEN the emitted sequences count on past 65535
  ASSERT_EQ(out.size(), 4u);
  for (std::size_t i = 0; i < out.size(); ++i) expect_consistent(out[i], 1, 65534 + i);
}

TEST_F(ReassemblerTest, handles_reordering_across_the_wrap) {
  // GIVEN sample 65535 and 65536 (wire 0) interleaved
  Reassembler r = make();
  const auto a = frames_of(1, 65535);
  const auto b = frames_of(1, 65536);
  const auto out = push_all(r, {a[0], b[0], a[1], b[1], a[2], b[2]});
  ASSERT_EQ(out.size(), 2u);
  expect_consistent(out[0], 1, 65535);
  expect_consistent(out[1], 1, 65536);
}

TEST_F(ReassemblerTest, keeps_interleaved_nodes_apart) {
  // GIVEN nodes 1 and 2 sending the same sequence numbers, frames interleaved
  Reassembler r = make({1, 2});
  const auto a = frames_of(1, 20);
  const auto b = frames_of(2, 20);
  const auto c = frames_of(2, 21);
  const auto out = push_all(r, {a[0], b[0], a[1], b[1], c[0], b[2], c[1], a[2], c[2]});
  // THEN each node's samples carry only its own frames
  ASSERT_EQ(out.size(), 3u);
  expect_consistent(out[0], 2, 20);
  expect_consistent(out[1], 1, 20);
  expect_consistent(out[2], 2, 21);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 0u);
  EXPECT_EQ(r.counters().out_of_order_frames, 1u);  // b[2] after c[0] of node 2
}

TEST_F(ReassemblerTest, counts_frames_with_unknown_ids_and_ignores_them) {
  // GIVEN node 1 configured
  Reassembler r = make();
  const auto f = frames_of(1, 30);
  CanFrame foreign = f[0];
  foreign.id = 0x701;  // a CANopen heartbeat
  CanFrame other_node = frames_of(3, 30)[1];
  CanFrame broadcast = f[1];
  broadcast.id = 0x280;  // node 0
  // WHEN pushed among the frames of sample 30
  const auto out = push_all(r, {f[0], foreign, other_node, broadcast, f[1], f[2]});
  // THEN the sample is intact and three unknown ids are counted
  ASSERT_EQ(out.size(), 1u);
  expect_consistent(out[0], 1, 30);
  EXPECT_EQ(r.counters().unknown_id_frames, 3u);
}

TEST_F(ReassemblerTest, counts_frames_with_a_wrong_dlc_and_does_not_use_them) {
  // GIVEN sample 40 whose magnetometer frame has DLC 7
  Reassembler r = make();
  auto f = frames_of(1, 40);
  CanFrame bad = f[1];
  bad.dlc = 7;
  const auto out = push_all(r, {f[0], bad, f[2]});
  // THEN no sample (it is missing a frame) and one wrong DLC counted
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(r.counters().wrong_dlc_frames, 1u);
  // AND the correct frame still completes it
  const auto s = r.push(f[1]);
  ASSERT_TRUE(s.has_value());
  expect_consistent(*s, 1, 40);
}

TEST_F(ReassemblerTest, counts_malformed_frames) {
  Reassembler r = make();
  CanFrame f = frames_of(1, 50)[2];
  f.data[2] = 9;  // gain code above 7
  EXPECT_FALSE(r.push(f).has_value());
  EXPECT_EQ(r.counters().malformed_frames, 1u);
}

TEST_F(ReassemblerTest, continues_the_sequence_after_a_node_restart) {
  // GIVEN node 1 at sequence 5000 with sample 5001 half received
  Reassembler r = make({1, 2});
  std::vector<CanFrame> before;
  append(before, frames_of(1, 5000));
  before.push_back(frames_of(1, 5001)[0]);
  ASSERT_EQ(push_all(r, before).size(), 1u);
  // WHEN the tool restarts and sends wire sequences 0 and 1 again
  ASSERT_TRUE(r.restart_node(1).ok());
  std::vector<CanFrame> after;
  append(after, frames_of(1, 0));
  append(after, frames_of(1, 1));
  const auto out = push_all(r, after);
  // THEN they come out as 5002 and 5003 (after the newest sequence seen, the dropped 5001),
  // and the half sample is counted as dropped
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].sequence, 5002u);
  EXPECT_EQ(out[1].sequence, 5003u);
  EXPECT_DOUBLE_EQ(out[0].alpha_x_deg, sample_of(1, 0).alpha_x_deg);
  EXPECT_EQ(r.counters().incomplete_samples_dropped, 1u);
  EXPECT_EQ(r.counters().node_restarts, 1u);
  EXPECT_EQ(r.counters().late_frames, 0u);
  // AND an unconfigured node cannot be restarted
  EXPECT_FALSE(r.restart_node(3).ok());
}

TEST_F(ReassemblerTest, counts_frames_of_a_restart_it_was_not_told_about_as_late) {
  // GIVEN node 1 at sequence 5000 WHEN sequence 0 arrives without restart_node()
  Reassembler r = make();
  std::vector<CanFrame> before;
  append(before, frames_of(1, 5000));
  ASSERT_EQ(push_all(r, before).size(), 1u);
  std::vector<CanFrame> after;
  append(after, frames_of(1, 0));
  // THEN nothing is emitted and the frames are counted, not joined
  EXPECT_TRUE(push_all(r, after).empty());
  EXPECT_EQ(r.counters().late_frames, 3u);
}

TEST_F(ReassemblerTest, refuses_bad_configurations) {
  EXPECT_FALSE(Reassembler::create({{}, 2}).ok());
  EXPECT_FALSE(Reassembler::create({{0}, 2}).ok());
  EXPECT_FALSE(Reassembler::create({{128}, 2}).ok());
  EXPECT_FALSE(Reassembler::create({{1, 1}, 2}).ok());
  EXPECT_FALSE(Reassembler::create({{1}, 0}).ok());
  EXPECT_FALSE(Reassembler::create({{1}, 17}).ok());
  EXPECT_TRUE(Reassembler::create({{1, 127}, 1}).ok());
}

}  // namespace
}  // namespace mwd::can
