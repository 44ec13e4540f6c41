#include "mwd/transport/fastdds_bus.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include <spdlog/spdlog.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "key_filter.hpp"
#include "mwd/transport/fastdds_security.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "mwd/transport/idl_convert.hpp"
#include "shared_memory_ports.hpp"

namespace mwd::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// Fast DDS keeps profiles per process and does not guard concurrent loading.
std::mutex& profiles_mutex() {
  static std::mutex mutex;
  return mutex;
}

core::Status load_builtin_profiles(dds::DomainParticipantFactory& factory) {
  // Loaded once: a second load would only re-define (and be refused for) the same names.
  static bool loaded = false;
  static core::Status result;
  const std::lock_guard<std::mutex> lock(profiles_mutex());
  if (!loaded) {
    const std::string xml = embedded_qos_profiles();
    if (factory.load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK) {
      result = {core::StatusCode::kParseError, "Fast DDS cannot parse the built-in profiles"};
    }
    loaded = true;
  }
  return result;
}

core::Status load_profiles_file(dds::DomainParticipantFactory& factory, const std::string& path) {
  // Fast DDS only logs why; say which of the two it is.
  if (!std::ifstream(path).good()) {
    return {core::StatusCode::kIoError, "cannot read Fast DDS profiles file '" + path + "'"};
  }
  const std::lock_guard<std::mutex> lock(profiles_mutex());
  if (factory.load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    return {core::StatusCode::kParseError,
            "Fast DDS cannot parse profiles file '" + path + "' (its log above says where)"};
  }
  return {};
}

WriterId writer_id(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WriterId id{};
  std::memcpy(id.data(), guid.guidPrefix.value, 12);
  std::memcpy(id.data() + 12, guid.entityId.value, 4);
  return id;
}

// A duration of a profile, or zero when it is infinite (or no longer than a microsecond).
std::chrono::microseconds finite_period(const eprosima::fastrtps::Duration_t& duration) {
  if (duration == eprosima::fastrtps::c_TimeInfinite) return std::chrono::microseconds{0};
  return std::chrono::microseconds{static_cast<std::int64_t>(duration.to_ns() / 1000)};
}

// Asserts a MANUAL_BY_TOPIC writer's liveliness on a timer, so that readers keep it as the owner
// while it has nothing to write (every write asserts it too). An exclusive writer starts at
// strength 0 and takes its own after the warm-up: a restarted primary then owns a tool only once
// its history holds what the standby was still delivering (docs/RIG.md).
class LivelinessTimer {
 public:
  LivelinessTimer(dds::DataWriter* writer, std::chrono::microseconds period, std::uint32_t strength,
                  std::chrono::milliseconds warmup, std::shared_ptr<spdlog::logger> logger)
      : writer_(writer),
        period_(period),
        strength_(strength),
        raise_at_(std::chrono::steady_clock::now() + warmup),
        logger_(std::move(logger)),
        thread_([this] { run(); }) {}
  ~LivelinessTimer() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  LivelinessTimer(const LivelinessTimer&) = delete;
  LivelinessTimer& operator=(const LivelinessTimer&) = delete;

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, period_, [this] { return stop_; })) {
      (void)writer_->assert_liveliness();
      if (strength_ > 0 && std::chrono::steady_clock::now() >= raise_at_) raise_strength();
    }
  }
  void raise_strength() {
    dds::DataWriterQos qos = writer_->get_qos();
    qos.ownership_strength().value = strength_;
    if (writer_->set_qos(qos) != ReturnCode_t::RETCODE_OK) {
      logger_->error("Fast DDS refused ownership strength {}: this writer stays at 0", strength_);
    } else {
      logger_->info("ownership strength {} taken", strength_);
    }
    strength_ = 0;  // once
  }

  dds::DataWriter* writer_;
  std::chrono::microseconds period_;
  std::uint32_t strength_;
  std::chrono::steady_clock::time_point raise_at_;
  std::shared_ptr<spdlog::logger> logger_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: it starts once the rest is in place
};

// Everything Fast DDS: shared by the bus and its endpoints, so the participant is deleted
// after the last endpoint, whatever order they are destroyed in.
struct BusState {
  std::shared_ptr<dds::DomainParticipantFactory> factory;
  dds::DomainParticipant* participant = nullptr;
  dds::Publisher* publisher = nullptr;
  dds::Subscriber* subscriber = nullptr;
  std::map<std::string, dds::Topic*> topics;
  FastDdsBusConfig config;
  std::string source;  // where the profiles came from, for errors
  std::shared_ptr<spdlog::logger> logger;
  std::atomic<std::uint64_t> rejected{0};
  // Registered on the participant at the first filtered subscription (key_filter.hpp); after
  // the participant in destruction order, as Fast DDS needs.
  std::unique_ptr<fastdds::KeyFilterFactory> key_filters;
  std::mutex key_filters_mutex;
  std::uint64_t filtered_topics = 0;  // names them apart

  BusState() = default;
  BusState(const BusState&) = delete;
  BusState& operator=(const BusState&) = delete;

  ~BusState() {
    if (participant == nullptr) return;
    // Endpoints are gone (they hold this state); topics, publisher and subscriber remain.
    if (participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK) {
      logger->error("Fast DDS could not delete the entities of participant '{}'",
                    config.participant_name);
    }
    if (factory->delete_participant(participant) != ReturnCode_t::RETCODE_OK) {
      logger->error("Fast DDS could not delete participant '{}'", config.participant_name);
    }
  }

  void reject(const std::string& topic, const std::string& why) {
    const std::uint64_t count = ++rejected;
    // Every one counts; the log shows the first few and then one in a thousand.
    if (count <= 10 || count % 1000 == 0) {
      logger->warn("{}: dropped a received sample: {} ({} dropped so far)", topic, why, count);
    }
  }
};

// A released instance is not unregistered: in Fast DDS 2.9.1 the writer frees an unregistered
// instance inside its walk over the acknowledged history, which the freeing shifts; the rig
// tests saw unregistered instances kept for good (one in eight), other tools' samples lost on a
// volatile writer, and the walk spinning for ever with the writer's lock held. Instead, a writer
// that has released kRenewAfter tools is replaced by a fresh one (renew): the fresh one matches
// the old one's readers before it takes the writes; the old one is retired, not deleted, until
// the next renewal, so that what it still has to deliver is repaired, never lost; deleting it
// frees everything it kept, and its readers see the instances only it wrote NOT_ALIVE_NO_WRITERS.
// With EXCLUSIVE ownership the writers hand over (hand_over) rather than just swap.
template <typename Msg>
class FastDdsWriter final : public Writer<Msg> {
 public:
  FastDdsWriter(std::shared_ptr<BusState> state, dds::DataWriter* writer,
                std::chrono::microseconds assert_period, std::uint32_t strength_after_warmup)
      : state_(std::move(state)),
        writer_(writer),
        assert_period_(assert_period),
        strength_after_warmup_(strength_after_warmup),
        raise_at_(std::chrono::steady_clock::now() + state_->config.ownership_warmup) {
    const dds::DataWriterQos qos = writer_->get_qos();
    exclusive_ = qos.ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS;
    const int max_instances = qos.resource_limits().max_instances;
    if (max_instances > 0) {
      // What the two writers keep: at most the tools active and twice this many released.
      renew_after_ =
          std::min<std::uint64_t>(kRenewAfter, static_cast<std::uint64_t>(max_instances) / 4);
    }
    liveliness_ = liveliness_of(writer_);
  }
  ~FastDdsWriter() override {
    liveliness_.reset();  // no more assertions before the writer goes
    incoming_liveliness_.reset();
    if (retired_ != nullptr) delete_writer(retired_);
    delete_writer(writer_);
  }
  FastDdsWriter(const FastDdsWriter&) = delete;
  FastDdsWriter& operator=(const FastDdsWriter&) = delete;

  core::Status write(const Msg& message) override {
    typename fastdds::TopicTraits<Msg>::Idl sample;
    if (auto status = fastdds::to_idl(message, sample); !status.ok()) return status;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!writer_->write(&sample)) {
      return {core::StatusCode::kIoError, std::string("Fast DDS did not take a sample of ") +
                                              fastdds::TopicTraits<Msg>::kTopic};
    }
    // During a hand-over the fresh writer writes the same sample; the current one's is what
    // readers take until they move to the fresh one.
    if (incoming_ != nullptr && !incoming_->write(&sample) && !incoming_refused_) {
      incoming_refused_ = true;
      state_->logger->warn("{}: the incoming writer refused a sample during its hand-over",
                           fastdds::TopicTraits<Msg>::kTopic);
    }
    return {};
  }

  core::Status unregister_instance(const Msg& key) override {
    (void)key;  // released with every other one at the next renewal
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (renew_after_ == 0 || ++released_ < renew_after_) return {};
      released_ = 0;
    }
    renew();
    return {};
  }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    return acknowledged(writer_, timeout);
  }

  int matched_readers() const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    return matched(writer_);
  }

  WriterId id() const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    return writer_id(writer_->guid());
  }

 private:
  static bool acknowledged(dds::DataWriter* writer, std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t max_wait(static_cast<std::int32_t>(ns / 1000000000),
                                                  static_cast<std::uint32_t>(ns % 1000000000));
    return writer->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
  }
  static int matched(dds::DataWriter* writer) {
    dds::PublicationMatchedStatus status;
    if (writer->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK) return 0;
    return status.current_count;
  }

  // A writer's liveliness assertions and, while the bus's warm-up lasts, its raise to the
  // participant's strength (a writer made during the warm-up is raised when the first one is).
  std::unique_ptr<LivelinessTimer> liveliness_of(dds::DataWriter* writer,
                                                 bool may_raise = true) const {
    if (assert_period_.count() == 0) return nullptr;
    const auto now = std::chrono::steady_clock::now();
    const bool raise = may_raise && strength_after_warmup_ > 0 && now < raise_at_;
    const auto warmup = raise
                            ? std::chrono::duration_cast<std::chrono::milliseconds>(raise_at_ - now)
                            : std::chrono::milliseconds(0);
    return std::make_unique<LivelinessTimer>(
        writer, assert_period_, raise ? strength_after_warmup_ : 0, warmup, state_->logger);
  }

  void delete_writer(dds::DataWriter* writer) {
    if (state_->publisher->delete_datawriter(writer) != ReturnCode_t::RETCODE_OK) {
      state_->logger->error("Fast DDS could not delete a writer of {}",
                            fastdds::TopicTraits<Msg>::kTopic);
    }
  }

  // Called by the releasing thread only, so writer_ changes nowhere else meanwhile.
  void renew() {
    dds::DataWriter* old = nullptr;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      old = writer_;
    }
    // The old writer's own topic: one message type may be written to two (the live attitude and
    // its kept history).
    const std::string topic = old->get_topic()->get_name();
    dds::DataWriter* fresh = state_->publisher->create_datawriter(old->get_topic(), old->get_qos());
    if (fresh == nullptr) {
      state_->logger->error("{}: Fast DDS refused a fresh writer; the old one stays", topic);
      return;
    }
    // A volatile reader gets only what is written after it matched.
    const int readers = matched(old);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (matched(fresh) < readers && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (exclusive_) {
      hand_over(old, fresh, topic);
    } else {
      auto liveliness = liveliness_of(fresh);
      const std::lock_guard<std::mutex> lock(mutex_);
      liveliness_ = std::move(liveliness);
      writer_ = fresh;
    }
    state_->logger->info("{}: writer renewed after {} tools released", topic, renew_after_);
    // The one retired before writes no more: what it wrote is acknowledged before it goes.
    if (retired_ != nullptr) {
      if (!acknowledged(retired_, std::chrono::seconds(2))) {
        state_->logger->warn("{}: a retired writer goes with samples not acknowledged", topic);
      }
      delete_writer(retired_);
    }
    retired_ = old;
  }

  // EXCLUSIVE ownership: a reader takes each tool from its owner, the strongest writer alive,
  // of equal strengths the older one (the lower GUID). The fresh writer has the old one's
  // strength, so samples it wrote alone would be dropped for as long as the old one lives. So
  // for a while both write every sample; then the old one drops to strength 0, and each reader
  // moves each tool to the strongest writer that has written it: the fresh one for a tool
  // written meanwhile (one sample may then come twice, which the log store keeps once), another
  // solver or the fresh one's next sample otherwise. Then the old one writes no more, and its
  // liveliness, no longer asserted, lapses within the lease.
  void hand_over(dds::DataWriter* old, dds::DataWriter* fresh, const std::string& topic) {
    auto fresh_liveliness = liveliness_of(fresh);
    // The old writer keeps asserting, at the strength it has: a raise still due would undo the
    // drop below (the fresh writer takes that raise over).
    auto old_liveliness = liveliness_of(old, false);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      liveliness_ = std::move(old_liveliness);
      incoming_ = fresh;
      incoming_refused_ = false;
      incoming_liveliness_ = std::move(fresh_liveliness);
    }
    // Both write, so that readers know the fresh writer for every tool that is written.
    std::this_thread::sleep_for(kHandOver / 2);
    dds::DataWriterQos qos = old->get_qos();
    qos.ownership_strength().value = 0;
    if (old->set_qos(qos) != ReturnCode_t::RETCODE_OK) {
      state_->logger->error("{}: Fast DDS refused to drop the old writer's strength", topic);
    }
    // Long enough for the strength update to reach every reader.
    std::this_thread::sleep_for(kHandOver / 2);
    std::unique_ptr<LivelinessTimer> retiring;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      retiring = std::move(liveliness_);
      liveliness_ = std::move(incoming_liveliness_);
      writer_ = fresh;
      incoming_ = nullptr;
    }
  }

  std::shared_ptr<BusState> state_;
  mutable std::mutex mutex_;  // guards writer_, which renew() replaces
  dds::DataWriter* writer_;
  std::chrono::microseconds assert_period_;
  std::uint32_t strength_after_warmup_;
  std::chrono::steady_clock::time_point raise_at_;  // the end of the bus's warm-up
  bool exclusive_ = false;
  std::uint64_t renew_after_ = 0;
  std::uint64_t released_ = 0;
  static constexpr std::uint64_t kRenewAfter = 100;
  static constexpr std::chrono::milliseconds kHandOver{1000};
  dds::DataWriter* retired_ = nullptr;   // the previous writer, until the next renewal
  dds::DataWriter* incoming_ = nullptr;  // the fresh writer during a hand-over
  bool incoming_refused_ = false;
  std::unique_ptr<LivelinessTimer> liveliness_;
  std::unique_ptr<LivelinessTimer> incoming_liveliness_;
};

// Takes every sample on Fast DDS's thread and hands the valid ones to the handler. The mutex
// is held while delivering, so a subscription's destructor waits for a running handler;
// recursive, because a handler may write to a topic it reads, and Fast DDS may deliver that
// on the same thread.
template <typename Msg>
class ReaderListener final : public dds::DataReaderListener {
 public:
  ReaderListener(BusState& state, Handler<Msg> handler)
      : state_(state), handler_(std::move(handler)) {}

  void on_data_available(dds::DataReader* reader) override {
    const std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (!active_) return;
    typename fastdds::TopicTraits<Msg>::Idl sample;
    dds::SampleInfo info;
    while (active_ && reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // an instance disposed or unregistered: no data
      Msg message;
      if (auto status = fastdds::from_idl(sample, message); !status.ok()) {
        state_.reject(fastdds::TopicTraits<Msg>::kTopic, status.message());
        continue;
      }
      ReceiveInfo receive{info.source_timestamp.to_ns(), info.reception_timestamp.to_ns(), {}};
      // The publication handle is the writer's GUID.
      std::memcpy(
          receive.writer.data(),
          static_cast<const eprosima::fastrtps::rtps::octet*>(info.publication_handle.value),
          receive.writer.size());
      try {
        handler_(message, receive);
      } catch (const std::exception& e) {
        // No exception may unwind into Fast DDS's thread.
        state_.logger->error("{}: handler failed: {}", fastdds::TopicTraits<Msg>::kTopic, e.what());
      } catch (...) {
        state_.logger->error("{}: handler failed", fastdds::TopicTraits<Msg>::kTopic);
      }
    }
  }

  void stop() {
    const std::lock_guard<std::recursive_mutex> lock(mutex_);
    active_ = false;
  }

 private:
  BusState& state_;
  Handler<Msg> handler_;
  std::recursive_mutex mutex_;
  bool active_ = true;
};

template <typename Msg>
class FastDdsSubscription final : public Subscription {
 public:
  FastDdsSubscription(std::shared_ptr<BusState> state, Handler<Msg> handler)
      : state_(std::move(state)), listener_(*state_, std::move(handler)) {}

  ~FastDdsSubscription() override {
    // First no more deliveries (waiting for a running one), then the reader. Fast DDS calls
    // the listener under the reader's lock, which delete_datareader takes too.
    listener_.stop();
    if (reader_ != nullptr &&
        (reader_->set_listener(nullptr) != ReturnCode_t::RETCODE_OK ||
         state_->subscriber->delete_datareader(reader_) != ReturnCode_t::RETCODE_OK)) {
      state_->logger->error("Fast DDS could not delete a reader of {}",
                            fastdds::TopicTraits<Msg>::kTopic);
    }
    // The filter after its topic, which refers to it.
    if (filtered_topic_ != nullptr && state_->participant->delete_contentfilteredtopic(
                                          filtered_topic_) != ReturnCode_t::RETCODE_OK) {
      state_->logger->error("Fast DDS could not delete the filtered topic of a reader of {}",
                            fastdds::TopicTraits<Msg>::kTopic);
      (void)filter_.release();  // still referred to: leaked rather than freed under it
    }
  }
  FastDdsSubscription(const FastDdsSubscription&) = delete;
  FastDdsSubscription& operator=(const FastDdsSubscription&) = delete;

  ReaderListener<Msg>& listener() { return listener_; }
  void set_reader(dds::DataReader* reader) { reader_ = reader; }
  void set_filter(std::unique_ptr<dds::IContentFilter> filter, dds::ContentFilteredTopic* topic) {
    filter_ = std::move(filter);
    filtered_topic_ = topic;
  }

  int matched_writers() const override {
    dds::SubscriptionMatchedStatus status;
    if (reader_ == nullptr ||
        reader_->get_subscription_matched_status(status) != ReturnCode_t::RETCODE_OK) {
      return 0;
    }
    return status.current_count;
  }

 private:
  std::shared_ptr<BusState> state_;
  ReaderListener<Msg> listener_;
  std::unique_ptr<dds::IContentFilter> filter_;
  dds::ContentFilteredTopic* filtered_topic_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

// One rig topic of the participant, both ways.
template <typename Msg>
class FastDdsTopicEndpoints final : public Publisher<Msg>, public Subscriber<Msg> {
 public:
  // topic: the message's own, or another of the same type (the attitude history).
  explicit FastDdsTopicEndpoints(std::shared_ptr<BusState> state,
                                 std::string topic = fastdds::TopicTraits<Msg>::kTopic)
      : state_(std::move(state)), topic_(std::move(topic)) {}

  core::Result<std::unique_ptr<Writer<Msg>>> make_writer() override {
    const std::string& topic = topic_;
    const std::string profile =
        endpoint_profile(state_->config, state_->config.writer_profiles, topic, ".writer");
    dds::DataWriterQos qos;
    if (state_->publisher->get_datawriter_qos_from_profile(profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      return core::Status{core::StatusCode::kInvalidArgument,
                          "no data_writer profile '" + profile + "' in " + state_->source};
    }
    // The strength is the participant's (primary or standby), not the profile's; with a
    // MANUAL_BY_TOPIC liveliness timer, taken after the warm-up.
    std::chrono::microseconds assert_period{0};
    std::uint32_t strength_after_warmup = 0;
    const bool manual = qos.liveliness().kind == dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
    if (qos.ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS) {
      const bool warm_up = manual && state_->config.ownership_warmup.count() > 0;
      qos.ownership_strength().value = warm_up ? 0 : state_->config.ownership_strength;
      if (warm_up) strength_after_warmup = state_->config.ownership_strength;
    }
    if (manual) {
      assert_period = finite_period(qos.liveliness().announcement_period);
      if (assert_period.count() == 0)
        assert_period = finite_period(qos.liveliness().lease_duration) / 4;
    }
    dds::DataWriter* writer = state_->publisher->create_datawriter(state_->topics.at(topic), qos);
    if (writer == nullptr) {
      return core::Status{core::StatusCode::kIoError, "Fast DDS refused a writer of " + topic +
                                                          " with profile '" + profile + "'"};
    }
    return std::unique_ptr<Writer<Msg>>(
        std::make_unique<FastDdsWriter<Msg>>(state_, writer, assert_period, strength_after_warmup));
  }

  core::Result<std::unique_ptr<Subscription>> subscribe(Handler<Msg> handler) override {
    return make_subscription(std::move(handler), nullptr);
  }

  core::Result<std::unique_ptr<Subscription>> subscribe_filtered(Handler<Msg> handler,
                                                                 KeyFilter filter) override {
    return make_subscription(std::move(handler), &filter);
  }

 private:
  core::Result<std::unique_ptr<Subscription>> make_subscription(Handler<Msg> handler,
                                                                KeyFilter* filter) {
    const std::string& topic = topic_;
    const std::string profile =
        endpoint_profile(state_->config, state_->config.reader_profiles, topic, ".reader");
    dds::DataReaderQos qos;
    if (state_->subscriber->get_datareader_qos_from_profile(profile, qos) !=
        ReturnCode_t::RETCODE_OK) {
      return core::Status{core::StatusCode::kInvalidArgument,
                          "no data_reader profile '" + profile + "' in " + state_->source};
    }
    auto subscription = std::make_unique<FastDdsSubscription<Msg>>(state_, std::move(handler));
    dds::TopicDescription* description = state_->topics.at(topic);
    if (filter != nullptr) {
      auto filtered = filtered_topic(*filter, *subscription);
      if (!filtered.ok()) return filtered.status();
      description = *filtered;
    }
    // The listener is in place before the first sample (a durable topic's history) arrives.
    dds::DataReader* reader =
        state_->subscriber->create_datareader(description, qos, &subscription->listener());
    if (reader == nullptr) {
      return core::Status{core::StatusCode::kIoError, "Fast DDS refused a reader of " + topic +
                                                          " with profile '" + profile + "'"};
    }
    subscription->set_reader(reader);
    return std::unique_ptr<Subscription>(std::move(subscription));
  }

  // The topic seen through `filter`, owned (with the filter) by the subscription.
  core::Result<dds::TopicDescription*> filtered_topic(KeyFilter& filter,
                                                      FastDdsSubscription<Msg>& subscription) {
    const std::string& topic = topic_;
    auto content = std::make_unique<fastdds::KeyContentFilter<Msg>>(std::move(filter));
    const std::lock_guard<std::mutex> lock(state_->key_filters_mutex);
    if (!state_->key_filters) {
      auto factory = std::make_unique<fastdds::KeyFilterFactory>();
      if (state_->participant->register_content_filter_factory(
              fastdds::kKeyFilterClass, factory.get()) != ReturnCode_t::RETCODE_OK) {
        return core::Status{core::StatusCode::kIoError, "Fast DDS refused the key filter"};
      }
      state_->key_filters = std::move(factory);
    }
    // The name is also the expression: the factory hands this filter to this topic only.
    const std::string name = topic + "/keys/" + std::to_string(++state_->filtered_topics);
    state_->key_filters->expect(name, content.get());
    dds::ContentFilteredTopic* filtered = state_->participant->create_contentfilteredtopic(
        name, state_->topics.at(topic), name, {}, fastdds::kKeyFilterClass);
    state_->key_filters->expect({}, nullptr);
    if (filtered == nullptr) {
      return core::Status{core::StatusCode::kIoError,
                          "Fast DDS refused a filtered topic of " + topic};
    }
    subscription.set_filter(std::move(content), filtered);
    return static_cast<dds::TopicDescription*>(filtered);
  }

  std::shared_ptr<BusState> state_;
  std::string topic_;
};

// Carries every rig topic both ways.
class FastDdsBus final : public MessageBus {
 public:
  explicit FastDdsBus(const std::shared_ptr<BusState>& state) : MessageBus("the Fast DDS bus") {
    std::apply([&](auto&... topic) { (carry(topic, state), ...); }, topics_);
    attitude_history_ =
        std::make_unique<FastDdsTopicEndpoints<AttitudeMsg>>(state, kAttitudeHistoryTopic);
    add_attitude_history(*attitude_history_, *attitude_history_);
  }

 private:
  template <typename Msg>
  using TopicSlot = std::unique_ptr<FastDdsTopicEndpoints<Msg>>;

  template <typename Msg>
  void carry(TopicSlot<Msg>& topic, const std::shared_ptr<BusState>& state) {
    topic = std::make_unique<FastDdsTopicEndpoints<Msg>>(state);
    add_publisher<Msg>(*topic);
    add_subscriber<Msg>(*topic);
  }

  messages::ForEachMessage<TopicSlot> topics_;
  TopicSlot<AttitudeMsg> attitude_history_;
};

template <typename Msg>
core::Status add_topic(BusState& state,
                       const std::string& topic = fastdds::TopicTraits<Msg>::kTopic) {
  dds::TypeSupport type(new typename fastdds::TopicTraits<Msg>::PubSubType());
  if (type.register_type(state.participant) != ReturnCode_t::RETCODE_OK) {
    return {core::StatusCode::kIoError, "Fast DDS refused type " + type.get_type_name()};
  }
  dds::Topic* created =
      state.participant->create_topic(topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    return {core::StatusCode::kIoError, "Fast DDS refused topic " + topic};
  }
  state.topics[topic] = created;
  return {};
}

core::Status check_overrides(const std::map<std::string, std::string>& overrides,
                             const char* what) {
  for (const auto& [topic, profile] : overrides) {
    if (find_fastdds_topic(topic) == nullptr) {
      return {core::StatusCode::kInvalidArgument,
              std::string(what) + " names unknown topic '" + topic + "'"};
    }
    if (profile.empty()) {
      return {core::StatusCode::kInvalidArgument,
              std::string(what) + " gives topic '" + topic + "' an empty profile name"};
    }
  }
  return {};
}

}  // namespace

bool is_owned_topic(const std::string& topic) {
  return topic == messages::kAttitudeTopic || topic == messages::kAttitudeHistoryTopic ||
         topic == messages::kSurveyStationTopic;
}

std::string endpoint_profile(const FastDdsBusConfig& config,
                             const std::map<std::string, std::string>& overrides,
                             const std::string& topic, const std::string& suffix) {
  const auto it = overrides.find(topic);
  std::string profile = it != overrides.end() ? it->second : topic + suffix;
  const std::string prefix = topic + ".";
  if (config.exclusive_ownership && is_owned_topic(topic) && profile.rfind(prefix, 0) == 0) {
    profile.insert(prefix.size(), "exclusive.");
  }
  return profile;
}

core::Result<std::unique_ptr<MessageBus>> make_fastdds_bus(const FastDdsBusConfig& config) {
  if (config.domain_id < 0 || config.domain_id > kMaxDomainId) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "domain id " + std::to_string(config.domain_id) + " is not in 0.." +
                            std::to_string(kMaxDomainId)};
  }
  if (config.ownership_strength > 0 && !config.exclusive_ownership) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "ownership strength " + std::to_string(config.ownership_strength) +
                            " needs exclusive ownership on the whole rig (bus: ownership: "
                            "exclusive on every participant)"};
  }
  if (auto status = check_overrides(config.writer_profiles, "writer_profiles"); !status.ok()) {
    return status;
  }
  if (auto status = check_overrides(config.reader_profiles, "reader_profiles"); !status.ok()) {
    return status;
  }

  auto state = std::make_shared<BusState>();
  state->factory = dds::DomainParticipantFactory::get_shared_instance();
  state->config = config;
  state->logger = config.logger ? config.logger : spdlog::default_logger();
  if (config.qos_file.empty()) {
    state->source = "the built-in profiles";
    if (auto status = load_builtin_profiles(*state->factory); !status.ok()) return status;
  } else {
    state->source = "'" + config.qos_file + "'";
    if (auto status = load_profiles_file(*state->factory, config.qos_file); !status.ok()) {
      return status;
    }
  }

  dds::DomainParticipantQos qos;
  if (state->factory->get_participant_qos_from_profile(config.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return core::Status{
        core::StatusCode::kInvalidArgument,
        "no participant profile '" + config.participant_profile + "' in " + state->source};
  }
  qos.name(config.participant_name);
  if (auto status = add_security(config, qos); !status.ok()) return status;
  if (qos.wire_protocol().participant_id < 0 && fastdds::uses_shared_memory(qos)) {
    // Never a port a participant killed before may have left mapped (shared_memory_ports.hpp).
    const auto id = fastdds::unused_shared_memory_participant_id(
        qos, static_cast<std::uint32_t>(config.domain_id));
    if (id) {
      qos.wire_protocol().participant_id = *id;
    } else {
      state->logger->warn(
          "every shared-memory port of domain {} has been used since the last "
          "reboot: Fast DDS picks one, which may be a killed participant's",
          config.domain_id);
    }
  }
  state->participant =
      state->factory->create_participant(static_cast<dds::DomainId_t>(config.domain_id), qos);
  if (state->participant == nullptr) {
    return core::Status{core::StatusCode::kIoError,
                        "Fast DDS could not start a participant on domain " +
                            std::to_string(config.domain_id) + " with profile '" +
                            config.participant_profile + "' of " + state->source +
                            security_note(config)};
  }
  if (const std::string secured = security_on_line(config); !secured.empty()) {
    state->logger->info("{}", secured);
  }
  state->publisher = state->participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  state->subscriber = state->participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (state->publisher == nullptr || state->subscriber == nullptr) {
    return core::Status{core::StatusCode::kIoError,
                        "Fast DDS could not create a publisher and a subscriber"};
  }
  for (auto status : {add_topic<RawSampleMsg>(*state), add_topic<AttitudeMsg>(*state),
                      add_topic<MagCalibrationMsg>(*state), add_topic<SurveyStationMsg>(*state),
                      add_topic<ServiceHealthMsg>(*state), add_topic<RigDepthMsg>(*state),
                      add_topic<AttitudeMsg>(*state, kAttitudeHistoryTopic)}) {
    if (!status.ok()) return status;
  }
  return std::unique_ptr<MessageBus>(std::make_unique<FastDdsBus>(state));
}

}  // namespace mwd::transport
