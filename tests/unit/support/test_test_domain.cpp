// The tests' DDS domain lock: two holders never get one id, and a held range says so.
#include <gtest/gtest.h>

#include "mwd/test/test_domain.hpp"

namespace mwd::test {
namespace {

// flock(2) locks of two open files conflict within one process too, as between two processes.
TEST(TestDomainTest, two_holders_of_one_range_get_two_ids_and_a_third_is_refused) {
  const int first = 300;  // locks only, of ids past DDS's 232 that no rig test takes
  TestDomain a(first, first + 1);
  TestDomain b(first, first + 1);
  ASSERT_GE(a.id(), first) << a.error();
  ASSERT_GE(b.id(), first) << b.error();
  EXPECT_NE(a.id(), b.id());
  TestDomain c(first, first + 1);
  EXPECT_EQ(c.id(), -1);
  EXPECT_NE(c.error().find("is held by another test process"), std::string::npos) << c.error();
}

TEST(TestDomainTest, an_id_is_free_again_once_its_holder_is_gone) {
  const int id = 302;  // this case's own
  int held = -1;
  {
    TestDomain a(id, id);
    ASSERT_EQ(a.id(), id) << a.error();
    held = a.id();
  }
  TestDomain again(id, id);
  EXPECT_EQ(again.id(), held) << again.error();
}

TEST(TestDomainTest, an_empty_range_is_an_error) {
  TestDomain none(5, 4);
  EXPECT_EQ(none.id(), -1);
  EXPECT_NE(none.error().find("no domain id in [5, 4]"), std::string::npos) << none.error();
}

}  // namespace
}  // namespace mwd::test
