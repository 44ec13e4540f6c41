// What the SocketCAN port says where it cannot work. Its behaviour on a real CAN stack is
// tested in tests/vm/ (this host's kernel may have no CAN at all).

#include "mwd/can/socketcan_port.hpp"

#include <gtest/gtest.h>

namespace mwd::can {
namespace {

TEST(SocketCanPortTest, says_why_it_cannot_open_a_missing_interface) {
  SocketCanOptions options;
  options.interface = "mwdnosuch0";
  auto port = SocketCanPort::open(options);
  ASSERT_FALSE(port.ok());
  EXPECT_EQ(port.status().code(), core::StatusCode::kIoError);
  // Either this kernel has no SocketCAN, or it has and the interface does not exist.
  const std::string& m = port.status().message();
  EXPECT_TRUE(m.find("SocketCAN") != std::string::npos ||
              m.find("no CAN interface 'mwdnosuch0'") != std::string::npos)
      << m;
}

TEST(SocketCanPortTest, refuses_an_interface_name_that_cannot_exist) {
  SocketCanOptions options;
  options.interface = "a-name-longer-than-ifnamsiz";
  EXPECT_EQ(SocketCanPort::open(options).status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_EQ(interface_is_up("").status().code(), core::StatusCode::kInvalidArgument);
}

TEST(SocketCanPortTest, interface_state_of_loopback_and_of_a_missing_interface) {
  auto lo = interface_is_up("lo");
  ASSERT_TRUE(lo.ok()) << lo.status().message();
  EXPECT_TRUE(lo.value());
  EXPECT_EQ(interface_is_up("mwdnosuch0").status().code(), core::StatusCode::kIoError);
}

TEST(SocketCanPortTest, node_filters_pass_the_sample_and_bootup_ids_of_each_node) {
  const auto filters = filters_for_nodes({1, 127});
  ASSERT_EQ(filters.size(), 8u);
  EXPECT_EQ(filters[0].id, 0x181u);
  EXPECT_EQ(filters[1].id, 0x281u);
  EXPECT_EQ(filters[2].id, 0x381u);
  EXPECT_EQ(filters[3].id, 0x701u);  // boot-up
  EXPECT_EQ(filters[6].id, 0x3FFu);
  EXPECT_EQ(filters[7].id, 0x77Fu);
  for (const auto& f : filters) EXPECT_EQ(f.mask, 0x7FFu);
}

}  // namespace
}  // namespace mwd::can
