// The MessageBus contract: the same cases over every backend that carries the rig's topics both
// ways (the in-process bus of the unit tests, and the Fast DDS bus: two participants in this
// process on a domain taken from the pid, UDP on 127.0.0.1). Per topic: what is written arrives
// once, field for field, for many keyed instances, in order per instance; a durable topic gives
// a late subscriber the last message of each key; and a bus refuses a topic it does not carry.
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "bus_test_support.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "mwd/transport/in_process_bus.hpp"
#include "mwd/transport/message_bus.hpp"
#include "test_messages.hpp"

namespace mwd::transport {
namespace {

using test::Inbox;
using test::key_of;

// ---- backends ----

// One bus: writers and readers share it.
class InProcessBackend {
 public:
  static constexpr const char* kName = "in-process";
  MessageBus& writer_side() { return bus_; }
  MessageBus& reader_side() { return bus_; }
  // A reader that joins after the writes: on one bus, the same bus.
  MessageBus& late_reader_side() { return bus_; }

 private:
  InProcessBus bus_;
};

// Separate participants for writing and reading, as separate services would be. The two are
// made once per process and shared by its cases (each case keys its messages apart): the
// loopback profile's unicast discovery reaches 32 participant ids per process, fewer than one
// pair per case would use when a whole run shares one process.
class FastDdsBackend {
 public:
  static constexpr const char* kName = "fastdds";
  MessageBus& writer_side() { return *shared().writer; }
  MessageBus& reader_side() { return *shared().reader; }
  // A participant that joins after the writes: its own, made when first asked for.
  MessageBus& late_reader_side() {
    if (!late_reader_) late_reader_ = make("contract-late-reader");
    return *late_reader_;
  }

 private:
  struct Pair {
    std::unique_ptr<MessageBus> writer = make("contract-writer");
    std::unique_ptr<MessageBus> reader = make("contract-reader");
  };
  static Pair& shared() {
    static Pair pair;
    return pair;
  }

  static std::unique_ptr<MessageBus> make(const std::string& name) {
    FastDdsBusConfig config;
    config.domain_id = 1 + static_cast<int>(::getpid() % 50);  // tests of other runs stay apart
    config.qos_file = MWD_QOS_TEST_FILE;
    config.participant_name = name;
    auto bus = make_fastdds_bus(config);
    if (!bus.ok()) ADD_FAILURE() << bus.status().message();
    return bus.ok() ? std::move(bus).value() : nullptr;
  }

  std::unique_ptr<MessageBus> late_reader_;
};

// ---- messages ----

template <typename Msg>
Msg make(const std::string& key, std::uint64_t n);
template <>
RawSampleMsg make(const std::string& key, std::uint64_t n) {
  return test::make_raw_sample(key, n);
}
template <>
AttitudeMsg make(const std::string& key, std::uint64_t n) {
  return test::make_attitude(key, n);
}
template <>
MagCalibrationMsg make(const std::string& key, std::uint64_t n) {
  return test::make_calibration(key, n);
}
template <>
SurveyStationMsg make(const std::string& key, std::uint64_t n) {
  return test::make_survey_station(key, n);
}
template <>
ServiceHealthMsg make(const std::string& key, std::uint64_t n) {
  return test::make_health(key, n);
}
template <>
RigDepthMsg make(const std::string& key, std::uint64_t n) {
  return test::make_rig_depth(key, n);
}

// The number n a message was made with: each maker puts it in a field of its own.
std::uint64_t number_of(const RawSampleMsg& m) {
  return m.sequence - 0x1'0000'0000ULL;
}
std::uint64_t number_of(const AttitudeMsg& m) {
  return m.sequence;
}
std::uint64_t number_of(const MagCalibrationMsg& m) {
  return static_cast<std::uint64_t>(m.t_created_ns - 42);
}
std::uint64_t number_of(const SurveyStationMsg& m) {
  return m.sample_count - 64;
}
std::uint64_t number_of(const ServiceHealthMsg& m) {
  return m.solutions_published - 1000;
}
std::uint64_t number_of(const RigDepthMsg& m) {
  return static_cast<std::uint64_t>(m.t_ns - 5000);
}

template <typename B, typename M>
struct Case {
  using Backend = B;
  using Msg = M;
};

template <typename B>
using EveryTopic =
    ::testing::Types<Case<B, RawSampleMsg>, Case<B, AttitudeMsg>, Case<B, MagCalibrationMsg>,
                     Case<B, SurveyStationMsg>, Case<B, ServiceHealthMsg>, Case<B, RigDepthMsg>>;

// Both backends, every topic: 12 cases.
using AllCases = ::testing::Types<
    Case<InProcessBackend, RawSampleMsg>, Case<InProcessBackend, AttitudeMsg>,
    Case<InProcessBackend, MagCalibrationMsg>, Case<InProcessBackend, SurveyStationMsg>,
    Case<InProcessBackend, ServiceHealthMsg>, Case<InProcessBackend, RigDepthMsg>,
    Case<FastDdsBackend, RawSampleMsg>, Case<FastDdsBackend, AttitudeMsg>,
    Case<FastDdsBackend, MagCalibrationMsg>, Case<FastDdsBackend, SurveyStationMsg>,
    Case<FastDdsBackend, ServiceHealthMsg>, Case<FastDdsBackend, RigDepthMsg>>;

// The durable topics (TRANSIENT_LOCAL in the profiles, replayed by the in-process bus).
using DurableCases =
    ::testing::Types<Case<InProcessBackend, MagCalibrationMsg>, Case<InProcessBackend, RigDepthMsg>,
                     Case<FastDdsBackend, MagCalibrationMsg>, Case<FastDdsBackend, RigDepthMsg>>;

class CaseNames {
 public:
  // e.g. "fastdds_mwd_raw_sample": letters, digits and '_' only, as test filters want.
  template <typename C>
  static std::string GetName(int) {
    std::string name = std::string(C::Backend::kName) + "_" + TopicOf<typename C::Msg>::kName;
    for (char& c : name) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return name;
  }
};

template <typename C>
class MessageBusContract : public ::testing::Test {
 protected:
  // Keys of this test only (another test of the run may share a Fast DDS domain).
  std::string prefix() const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return std::string(info->name()) + "/" + std::to_string(::getpid()) + "/";
  }
  typename C::Backend backend_;
};
TYPED_TEST_SUITE(MessageBusContract, AllCases, CaseNames);

TYPED_TEST(MessageBusContract, carries_the_topic_both_ways) {
  using Msg = typename TypeParam::Msg;
  // GIVEN the backend  THEN it writes and reads the topic
  EXPECT_TRUE(this->backend_.writer_side().template publishes<Msg>());
  EXPECT_TRUE(this->backend_.reader_side().template subscribes<Msg>());
}

TYPED_TEST(MessageBusContract, delivers_each_keyed_instance_once_in_order_and_intact) {
  using Msg = typename TypeParam::Msg;
  const std::string prefix = this->prefix();
  // GIVEN a subscription on the reader side and a writer on the writer side, matched
  Inbox<Msg> inbox(prefix);
  auto subscription = this->backend_.reader_side().template subscribe<Msg>(inbox.handler());
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();
  auto writer = this->backend_.writer_side().template writer<Msg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE(test::write_until_matched(**writer, inbox, make<Msg>(prefix + "probe", 0)));
  // WHEN 20 instances (more than Fast DDS's default 10) get three messages each, a round at a
  // time (a topic that keeps the last message per instance may replace one not yet taken)
  constexpr std::uint64_t kKeys = 20;
  constexpr std::uint64_t kPerKey = 3;
  std::vector<std::string> keys;
  for (std::uint64_t k = 1; k <= kKeys; ++k) keys.push_back(prefix + "K" + std::to_string(k));
  for (std::uint64_t round = 1; round <= kPerKey; ++round) {
    for (std::uint64_t k = 1; k <= kKeys; ++k) {
      ASSERT_TRUE((*writer)->write(make<Msg>(keys[k - 1], k * 10 + round)).ok());
    }
    ASSERT_TRUE(inbox.wait_until([&](const auto& all) {
      for (const auto& key : keys) {
        if (Inbox<Msg>::count_key(all, key) < round) return false;
      }
      return true;
    })) << "round "
        << round;
  }
  // THEN each instance got its three messages once each, in the order written, field for field
  const auto all = inbox.all();
  for (std::uint64_t k = 1; k <= kKeys; ++k) {
    SCOPED_TRACE(keys[k - 1]);
    std::vector<Msg> got;
    for (const auto& r : all) {
      if (key_of(r.message) == keys[k - 1]) got.push_back(r.message);
    }
    ASSERT_EQ(got.size(), kPerKey);
    for (std::uint64_t round = 1; round <= kPerKey; ++round) {
      EXPECT_EQ(number_of(got[round - 1]), k * 10 + round);
      test::expect_same(make<Msg>(keys[k - 1], k * 10 + round), got[round - 1]);
    }
  }
}

TYPED_TEST(MessageBusContract, a_destroyed_subscription_gets_nothing_more) {
  using Msg = typename TypeParam::Msg;
  const std::string prefix = this->prefix();
  // GIVEN two matched subscriptions of the topic
  Inbox<Msg> kept(prefix);
  Inbox<Msg> dropped(prefix);
  auto kept_sub = this->backend_.reader_side().template subscribe<Msg>(kept.handler());
  auto dropped_sub = this->backend_.reader_side().template subscribe<Msg>(dropped.handler());
  ASSERT_TRUE(kept_sub.ok() && dropped_sub.ok());
  auto writer = this->backend_.writer_side().template writer<Msg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE(test::write_until_matched(**writer, dropped, make<Msg>(prefix + "probe", 0)));
  ASSERT_TRUE(kept.wait_for_key(prefix + "probe"));
  // WHEN one subscription is destroyed and a message is written
  dropped_sub.value().reset();
  const std::size_t dropped_before = dropped.all().size();
  ASSERT_TRUE((*writer)->write(make<Msg>(prefix + "after", 7)).ok());
  // THEN the other gets it, and the destroyed one got nothing after its end
  ASSERT_TRUE(kept.wait_for_key(prefix + "after"));
  EXPECT_EQ(dropped.all().size(), dropped_before);
}

template <typename C>
class DurableTopicContract : public MessageBusContract<C> {};
TYPED_TEST_SUITE(DurableTopicContract, DurableCases, CaseNames);

TYPED_TEST(DurableTopicContract, a_late_subscriber_gets_the_last_message_of_each_key) {
  using Msg = typename TypeParam::Msg;
  const std::string prefix = this->prefix();
  // GIVEN a writer that wrote A twice (the second replaces the first) and B once, while no
  // reader of this test listened
  auto writer = this->backend_.writer_side().template writer<Msg>();
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  ASSERT_TRUE((*writer)->write(make<Msg>(prefix + "A", 1)).ok());
  ASSERT_TRUE((*writer)->write(make<Msg>(prefix + "A", 2)).ok());
  ASSERT_TRUE((*writer)->write(make<Msg>(prefix + "B", 3)).ok());
  // WHEN a reader joins afterwards
  Inbox<Msg> inbox(prefix);
  auto subscription = this->backend_.late_reader_side().template subscribe<Msg>(inbox.handler());
  ASSERT_TRUE(subscription.ok()) << subscription.status().message();
  // THEN it gets the last message of A and of B, once each
  ASSERT_TRUE(inbox.wait_until([&](const auto& all) {
    return Inbox<Msg>::count_key(all, prefix + "A") > 0 &&
           Inbox<Msg>::count_key(all, prefix + "B") > 0;
  }));
  const auto all = inbox.all();
  ASSERT_EQ(all.size(), 2U);
  for (const auto& r : all) {
    const std::uint64_t n = key_of(r.message) == prefix + "A" ? 2 : 3;
    test::expect_same(make<Msg>(key_of(r.message), n), r.message);
  }
}

// ---- a narrow backend: what is not carried is refused ----

// Writes rig depth and nothing else (as the rig-depth service would need).
class DepthOnlyBus final : public MessageBus {
 public:
  explicit DepthOnlyBus(MessageBus& inner) : MessageBus("the depth-only bus"), depth_(inner) {
    add_publisher(depth_);
  }

 private:
  class Depth final : public Publisher<RigDepthMsg> {
   public:
    explicit Depth(MessageBus& inner) : inner_(inner) {}
    base::Result<std::unique_ptr<Writer<RigDepthMsg>>> make_writer() override {
      return inner_.writer<RigDepthMsg>();
    }

   private:
    MessageBus& inner_;
  };
  Depth depth_;
};

template <typename C>
class NarrowBusContract : public ::testing::Test {};
TYPED_TEST_SUITE(NarrowBusContract, EveryTopic<InProcessBackend>, CaseNames);

TYPED_TEST(NarrowBusContract, refuses_what_it_does_not_carry_naming_bus_topic_and_direction) {
  using Msg = typename TypeParam::Msg;
  // GIVEN a bus that carries rig-depth writes only
  InProcessBus inner;
  DepthOnlyBus bus(inner);
  const std::string topic = TopicOf<Msg>::kName;
  // WHEN asked to read the topic  THEN refused, saying who, what and which way
  auto subscription = bus.subscribe<Msg>([](const Msg&, const ReceiveInfo&) {});
  EXPECT_FALSE(bus.subscribes<Msg>());
  ASSERT_FALSE(subscription.ok());
  EXPECT_EQ(subscription.status().code(), base::StatusCode::kInvalidArgument);
  EXPECT_EQ(subscription.status().message(), "the depth-only bus does not read topic " + topic);
  // AND a writer of anything but rig depth is refused the same way
  auto writer = bus.writer<Msg>();
  if constexpr (std::is_same_v<Msg, RigDepthMsg>) {
    EXPECT_TRUE(bus.publishes<Msg>());
    EXPECT_TRUE(writer.ok()) << writer.status().message();
  } else {
    EXPECT_FALSE(bus.publishes<Msg>());
    ASSERT_FALSE(writer.ok());
    EXPECT_EQ(writer.status().code(), base::StatusCode::kInvalidArgument);
    EXPECT_EQ(writer.status().message(), "the depth-only bus does not write topic " + topic);
  }
}

}  // namespace
}  // namespace mwd::transport
