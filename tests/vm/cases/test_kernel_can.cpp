// The kernel's CAN stack as the project's services use it: vcan0, raw sockets, kernel filters,
// and a link that goes down and comes back. Runs inside the VM (tests/vm/run-vm.sh).

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <set>

#include "vm_support.hpp"

namespace mwd::vm {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

class KernelCanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Every case starts from the guest's setup: vcan0 up.
    ASSERT_EQ(interface_is_up(kInterface), std::optional<bool>(true)) << "vcan0 is not up";
  }
};

TEST_F(KernelCanTest, raw_socket_on_vcan0_receives_its_own_frame) {
  // GIVEN a raw CAN socket bound to vcan0 that asks for its own messages
  RawCanSocket socket_under_test;
  ASSERT_TRUE(socket_under_test.ok()) << socket_under_test.error();
  ASSERT_TRUE(socket_under_test.set_receive_own_messages(true)) << std::strerror(errno);

  // WHEN it sends a frame
  const can_frame sent = make_frame(0x181, {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x02, 0x03, 0x04});
  ASSERT_TRUE(socket_under_test.send(sent)) << std::strerror(errno);

  // THEN the same frame comes back to it
  const std::optional<can_frame> received = socket_under_test.receive(seconds(5));
  ASSERT_TRUE(received.has_value()) << "own frame not received";
  EXPECT_EQ(received->can_id, 0x181u);
  EXPECT_EQ(received->can_dlc, 8u);
  EXPECT_EQ(to_compact(*received), "181#DEADBEEF01020304");
}

TEST_F(KernelCanTest, raw_socket_without_own_messages_does_not_receive_its_frame) {
  // GIVEN two raw sockets on vcan0, the sender with the default (no own messages)
  RawCanSocket sender;
  RawCanSocket listener;
  ASSERT_TRUE(sender.ok()) << sender.error();
  ASSERT_TRUE(listener.ok()) << listener.error();

  // WHEN the sender sends one frame, then a second one
  ASSERT_TRUE(sender.send(make_frame(0x100, {0x01}))) << std::strerror(errno);
  ASSERT_TRUE(sender.send(make_frame(0x101, {0x02}))) << std::strerror(errno);

  // THEN the other socket gets both (the local loopback), the sender neither
  const std::optional<can_frame> first = listener.receive(seconds(5));
  const std::optional<can_frame> second = listener.receive(seconds(5));
  ASSERT_TRUE(first.has_value() && second.has_value());
  EXPECT_EQ(to_compact(*first), "100#01");
  EXPECT_EQ(to_compact(*second), "101#02");
  EXPECT_FALSE(sender.receive(milliseconds(200)).has_value());
}

TEST_F(KernelCanTest, kernel_filter_passes_only_the_filtered_ids) {
  // GIVEN a socket whose kernel filter passes 0x123 exactly and 0x580-0x58F (a CANopen-like
  // function code with any node id)
  RawCanSocket filtered;
  ASSERT_TRUE(filtered.ok()) << filtered.error();
  ASSERT_TRUE(filtered.set_filters({{0x123, CAN_SFF_MASK}, {0x580, 0x7F0}}))
      << std::strerror(errno);

  // WHEN cangen sends 500 frames with random ids, then every standard id 0x000-0x7FF in turn,
  // and a last marker frame 123#DEADBEEF
  const auto random_run = test::run_process(
      {can_util("cangen"), kInterface, "-n", "500", "-g", "0", "-p", "100", "-I", "r", "-L", "8"});
  ASSERT_EQ(random_run.exit_code, 0) << random_run.err;
  const auto every_id = test::run_process({can_util("cangen"), kInterface, "-n", "2048", "-g", "0",
                                           "-p", "100", "-I", "i", "-L", "1", "-D", "i"});
  ASSERT_EQ(every_id.exit_code, 0) << every_id.err;
  const auto marker = test::run_process({can_util("cansend"), kInterface, "123#DEADBEEF"});
  ASSERT_EQ(marker.exit_code, 0) << marker.err;

  // THEN every frame it got has a filtered id, and the sweep's 17 matching ids all came
  std::set<canid_t> ids_seen;
  bool marker_seen = false;
  int frames = 0;
  while (!marker_seen) {
    const std::optional<can_frame> frame = filtered.receive(seconds(5));
    ASSERT_TRUE(frame.has_value()) << "marker frame not received after " << frames << " frames";
    ++frames;
    const canid_t id = frame->can_id & CAN_SFF_MASK;
    EXPECT_TRUE(id == 0x123 || (id & 0x7F0) == 0x580) << "filter passed " << to_compact(*frame);
    ids_seen.insert(id);
    marker_seen = to_compact(*frame) == "123#DEADBEEF";
  }
  std::set<canid_t> expected{0x123};
  for (canid_t id = 0x580; id <= 0x58F; ++id) expected.insert(id);
  EXPECT_EQ(ids_seen, expected);
  EXPECT_GE(frames, 18);  // the sweep's 17 and the marker, plus any random hits
}

TEST_F(KernelCanTest, send_fails_with_enetdown_while_the_link_is_down_and_works_after_up) {
  // GIVEN a socket bound to vcan0 that receives its own messages
  LinkRestorer restore_link(kInterface);
  RawCanSocket socket_under_test;
  ASSERT_TRUE(socket_under_test.ok()) << socket_under_test.error();
  ASSERT_TRUE(socket_under_test.set_receive_own_messages(true)) << std::strerror(errno);

  // WHEN the link goes down
  const auto down = ip({"link", "set", kInterface, "down"});
  ASSERT_EQ(down.exit_code, 0) << down.err;
  EXPECT_EQ(interface_is_up(kInterface), std::optional<bool>(false));

  // THEN a send fails with ENETDOWN
  errno = 0;
  EXPECT_FALSE(socket_under_test.send(make_frame(0x200, {0xAA})));
  EXPECT_EQ(errno, ENETDOWN) << std::strerror(errno);

  // WHEN it comes back up
  const auto up = ip({"link", "set", kInterface, "up"});
  ASSERT_EQ(up.exit_code, 0) << up.err;

  // THEN the same socket sends again and gets its frame back
  ASSERT_TRUE(socket_under_test.send(make_frame(0x201, {0xBB}))) << std::strerror(errno);
  std::optional<can_frame> received = socket_under_test.receive(seconds(5));
  const int first_error = socket_under_test.last_error();
  if (!received.has_value()) received = socket_under_test.receive(seconds(5));
  ASSERT_TRUE(received.has_value()) << "first read errno " << first_error;
  EXPECT_EQ(to_compact(*received), "201#BB");
  EXPECT_EQ(first_error, 0) << std::strerror(first_error);
}

TEST_F(KernelCanTest, every_bound_socket_reports_enetdown_once_after_the_link_went_down) {
  // GIVEN a socket on vcan0 that only reads, and another that only sends
  LinkRestorer restore_link(kInterface);
  RawCanSocket reader;
  RawCanSocket sender;
  ASSERT_TRUE(reader.ok()) << reader.error();
  ASSERT_TRUE(sender.ok()) << sender.error();

  // WHEN the link goes down
  const auto down = ip({"link", "set", kInterface, "down"});
  ASSERT_EQ(down.exit_code, 0) << down.err;

  // THEN the reader's next read fails with ENETDOWN: the kernel leaves that notice on every
  // bound socket, and a reader must take it as "the link went down", not as a broken socket
  EXPECT_FALSE(reader.receive(seconds(5)).has_value());
  EXPECT_EQ(reader.last_error(), ENETDOWN) << std::strerror(reader.last_error());

  // WHEN the link comes back up
  const auto up = ip({"link", "set", kInterface, "up"});
  ASSERT_EQ(up.exit_code, 0) << up.err;

  // THEN the sender, which did nothing while the link was down, gets the same notice on its
  // first send although the link is up again, and its next send goes out
  errno = 0;
  EXPECT_FALSE(sender.send(make_frame(0x203, {0xDD})));
  EXPECT_EQ(errno, ENETDOWN) << std::strerror(errno);
  ASSERT_TRUE(sender.send(make_frame(0x204, {0xEE}))) << std::strerror(errno);

  // AND the same reader, still bound, gets that frame and nothing else
  const std::optional<can_frame> received = reader.receive(seconds(5));
  ASSERT_TRUE(received.has_value()) << std::strerror(reader.last_error());
  EXPECT_EQ(to_compact(*received), "204#EE");
}

}  // namespace
}  // namespace mwd::vm
