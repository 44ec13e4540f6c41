// mwd-calibrate on a real Fast DDS bus: its own DDS domain ids (61-63), the loopback-only
// profile, the real executable, and this test as the other participant.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "calibrate_test_support.hpp"
#include "mwd/common/calibration_file.hpp"
#include "mwd/test/process.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::calibrate {
namespace {

class CalibrateBusTest : public ::testing::Test {
 protected:
  std::unique_ptr<transport::MessageBus> make_bus(int domain_id) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = loopback_qos();
    config.participant_name = "calibrate-test";
    auto bus = transport::make_fastdds_bus(config);
    EXPECT_TRUE(bus.ok()) << bus.status().message();
    return bus.ok() ? std::move(bus).value() : nullptr;
  }

  static std::string loopback_qos() {
    return std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd_test_loopback.xml";
  }

  std::vector<std::string> command(int domain_id, std::vector<std::string> args) const {
    std::vector<std::string> argv{MWD_CALIBRATE_BIN, "--domain-id", std::to_string(domain_id),
                                  "--qos-file", loopback_qos()};
    for (auto& a : args) argv.push_back(std::move(a));
    return argv;
  }

  test::TempDir dir_;
};

TEST_F(CalibrateBusTest, published_calibration_reaches_a_subscriber_that_joins_later) {
  // GIVEN mwd-calibrate that fitted a CSV, saved it and published it, staying up until stopped
  constexpr int kDomain = 61;
  const std::string csv = dir_.file("samples.csv");
  const std::string output = dir_.file("cal.json");
  test::write_file(csv, test::ellipsoid_rows(300, test::iron_errors()).csv);
  mwd::test::ChildProcess child(
      command(kDomain, {"--csv", csv, "--tool", "T61", "--ref-field-nt", "50000", "--publish",
                        "--publish-wait-s", "0", "--output", output}),
      dir_.file("calibrate.out"), dir_.file("calibrate.err"));
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(mwd::test::eventually(
      [&] { return child.err().find("keeping it on the bus") != std::string::npos; },
      std::chrono::seconds(30)))
      << child.err();

  // WHEN a subscriber joins the domain after the calibration was written
  auto bus = make_bus(kDomain);
  ASSERT_NE(bus, nullptr);
  std::mutex mutex;
  std::vector<transport::MagCalibrationMsg> received;
  auto subscription = bus->subscribe<transport::MagCalibrationMsg>(
      [&](const transport::MagCalibrationMsg& m, const transport::ReceiveInfo&) {
        const std::lock_guard<std::mutex> lock(mutex);
        received.push_back(m);
      });
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();

  // THEN it receives the durable calibration, the same as the file
  ASSERT_TRUE(mwd::test::eventually(
      [&] {
        const std::lock_guard<std::mutex> lock(mutex);
        return !received.empty();
      },
      std::chrono::seconds(20)));
  auto saved = common::load_calibration_file(output);
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  {
    const std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(received[0].tool_id, "T61");
    EXPECT_EQ(received[0].method, "ellipsoid");
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(received[0].offset_counts[i], saved->offset_counts(i));
    }
    EXPECT_DOUBLE_EQ(received[0].matrix[4], saved->matrix(1, 1));
  }
  // AND SIGTERM ends the wait with success
  EXPECT_EQ(child.stop(), std::optional<int>(0)) << child.err();
}

TEST_F(CalibrateBusTest, ellipsoid_collects_the_tools_raw_samples_from_the_bus) {
  // GIVEN this test publishing simulated raw samples of tool T62 (and of another tool)
  constexpr int kDomain = 62;
  auto bus = make_bus(kDomain);
  ASSERT_NE(bus, nullptr);
  auto writer = bus->writer<transport::RawSampleMsg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  const auto rows = test::ellipsoid_rows(400, test::iron_errors());
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    std::uint64_t sequence = 0;
    while (!stop) {
      const Eigen::Vector3d& c = rows.counts[sequence % rows.counts.size()];
      transport::RawSampleMsg msg;
      msg.tool_id = "T62";
      msg.sequence = sequence++;
      msg.mag_counts = {c.x(), c.y(), c.z()};
      (void)(*writer)->write(msg);
      msg.tool_id = "NOT-T62";
      msg.mag_counts = {1.0, 2.0, 3.0};
      (void)(*writer)->write(msg);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });

  // WHEN mwd-calibrate collects 250 samples of T62 and fits them
  const std::string output = dir_.file("cal.json");
  mwd::test::ChildProcess child(
      command(kDomain, {"--tool", "T62", "--samples", "250", "--output", output, "--json"}),
      dir_.file("calibrate.out"), dir_.file("calibrate.err"));
  const auto code = child.wait_for_exit(std::chrono::seconds(60));
  stop = true;
  publisher.join();

  // THEN the file holds the tool's hard iron, within a count
  ASSERT_EQ(code, std::optional<int>(0)) << child.err();
  auto saved = common::load_calibration_file(output);
  ASSERT_TRUE(saved.ok()) << saved.status().message();
  const Eigen::Vector3d expected = test::iron_errors().hard_iron_nT * test::kCountsPerNt;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(saved->offset_counts(axis), expected(axis), 1.0) << "axis " << axis;
  }
  EXPECT_NE(child.out().find("\"sample_count\": 250"), std::string::npos) << child.out();
}

TEST_F(CalibrateBusTest, sigterm_while_collecting_exits_130_and_saves_nothing) {
  // GIVEN mwd-calibrate waiting for samples of a tool that nobody publishes
  const std::string output = dir_.file("cal.json");
  mwd::test::ChildProcess child(
      command(63, {"--tool", "SILENT", "--seconds", "600", "--output", output}),
      dir_.file("calibrate.out"), dir_.file("calibrate.err"));
  ASSERT_TRUE(mwd::test::eventually(
      [&] { return child.err().find("Turn the tool slowly") != std::string::npos; },
      std::chrono::seconds(30)))
      << child.err();
  // WHEN it is sent SIGTERM THEN it stops as interrupted, without a file
  EXPECT_EQ(child.stop(), std::optional<int>(130)) << child.err();
  EXPECT_NE(child.err().find("interrupted after 0 samples; nothing saved"), std::string::npos)
      << child.err();
  EXPECT_FALSE(std::filesystem::exists(output));
}

}  // namespace
}  // namespace mwd::calibrate
