// The `can:` section and the node map both sides of the bus read.

#include "mwd/can/can_link_config.hpp"

#include <gtest/gtest.h>

namespace mwd::can {
namespace {

class CanLinkConfigTest : public ::testing::Test {
 protected:
  core::Status read(const std::string& yaml, CanLinkConfig& config) {
    return read_can_link_config(YAML::Load(yaml), config, "test.can");
  }
};

TEST_F(CanLinkConfigTest, reads_every_key) {
  CanLinkConfig c;
  ASSERT_TRUE(read("{interface: can1, nodes: {probe-a: 5, probe-b: 6}, send_timeout_ms: 20, "
                   "reorder_window: 4, reconnect_interval_ms: 250, kernel_filters: false}",
                   c)
                  .ok());
  EXPECT_EQ(c.interface, "can1");
  ASSERT_EQ(c.nodes.size(), 2u);
  EXPECT_EQ(c.send_timeout_ms, 20);
  EXPECT_EQ(c.reorder_window, 4u);
  EXPECT_EQ(c.reconnect_interval_ms, 250);
  EXPECT_FALSE(c.kernel_filters);
  auto map = make_node_map(c, {});
  ASSERT_TRUE(map.ok());
  EXPECT_EQ(map.value().node_of("probe-b"), 6);
  EXPECT_EQ(map.value().tool_of(5), "probe-a");
}

TEST_F(CanLinkConfigTest, rejects_bad_values_naming_the_key) {
  for (const char* yaml : {"{interfce: can0}", "{nodes: {tool-1: 0}}", "{nodes: {tool-1: 128}}",
                           "{nodes: [1, 2]}", "{reorder_window: 17}", "{send_timeout_ms: 0}",
                           "{reconnect_interval_ms: -5}", "{nodes: {tool-1: x}}"}) {
    CanLinkConfig c;
    const core::Status st = read(yaml, c);
    EXPECT_EQ(st.code(), core::StatusCode::kInvalidArgument) << yaml;
    EXPECT_NE(st.message().find("test.can"), std::string::npos) << st.message();
  }
}

TEST_F(CanLinkConfigTest, default_naming_maps_tool_n_to_node_n) {
  auto map = make_node_map(CanLinkConfig{}, {"tool-1", "tool-12", "tool-127"});
  ASSERT_TRUE(map.ok()) << map.status().message();
  EXPECT_EQ(map.value().node_of("tool-12"), 12);
  EXPECT_EQ(map.value().node_ids(), (std::vector<std::uint8_t>{1, 12, 127}));
  for (const char* bad : {"tool-0", "tool-128", "probe", "tool-", "tool-1x"}) {
    EXPECT_FALSE(make_node_map(CanLinkConfig{}, {bad}).ok()) << bad;
  }
}

TEST_F(CanLinkConfigTest, node_map_refuses_a_node_given_twice) {
  auto map = NodeMap::from_pairs({{"a", 3}, {"b", 3}});
  ASSERT_FALSE(map.ok());
  EXPECT_NE(map.status().message().find("node 3"), std::string::npos) << map.status().message();
}

TEST_F(CanLinkConfigTest, parses_node_flags) {
  auto pair = parse_node_assignment("tool-7=42");
  ASSERT_TRUE(pair.ok());
  EXPECT_EQ(pair.value().first, "tool-7");
  EXPECT_EQ(pair.value().second, 42);
  for (const char* bad : {"tool-7", "=3", "tool-7=", "tool-7=200", "tool-7=3a"}) {
    EXPECT_FALSE(parse_node_assignment(bad).ok()) << bad;
  }
}

}  // namespace
}  // namespace mwd::can
