#include "mwd/core/qc_flags.hpp"

#include <gtest/gtest.h>

namespace mwd::core {
namespace {

TEST(QcFlagsTest, names_round_trip) {
  const std::uint32_t flags = kQcDipOutOfTolerance | kQcAzimuthUndefined | kQcNonFinite;
  const std::string text = qc_to_string(flags);
  EXPECT_EQ(text, "non_finite|dip_out_of_tolerance|azimuth_undefined");
  const auto back = qc_from_string(text);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, flags);
  EXPECT_EQ(qc_to_string(kQcOk), "ok");
  EXPECT_EQ(*qc_from_string("ok"), kQcOk);
}

TEST(QcFlagsTest, rejects_unknown_names_and_keeps_unknown_bits_visible) {
  EXPECT_FALSE(qc_from_string("ok|bogus").ok());
  EXPECT_FALSE(qc_from_string("bogus").ok());
  EXPECT_EQ(qc_to_string(1u << 30), "unknown_1073741824");
}

}  // namespace
}  // namespace mwd::core
