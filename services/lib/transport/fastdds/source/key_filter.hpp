#pragma once
// A KeyFilter (message_bus.hpp) as a Fast DDS content filter: the reader's RTPS layer evaluates
// it before a sample enters the reader's history, so a refused key never takes an instance of
// the reader (its max_instances stays for the allowed keys) and the sample is acknowledged as
// irrelevant (a reliable flooder is not held up either).
//
// Evaluated by the reader only: the factory makes the one filter a subscription hands it and
// refuses every other request, so a writer of the same participant does not filter for the
// reader (it would mark the samples it passes, and the reader would not count the ones it
// drops). A writer in another process filters only with this factory registered, which only a
// participant with a filtered subscription has; its request is refused the same way.

#include <mutex>
#include <string>
#include <utility>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include "mwd/transport/idl_convert.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::transport::fastdds {

inline constexpr const char* kKeyFilterClass = "MWD_KEY_FILTER";

template <typename Msg>
class KeyContentFilter final : public eprosima::fastdds::dds::IContentFilter {
 public:
  explicit KeyContentFilter(KeyFilter filter) : filter_(std::move(filter)) {}

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&,
                const GUID_t&) const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    typename TopicTraits<Msg>::Idl sample;
    Msg message;
    // deserialize only reads the payload; its signature is not const. A sample that cannot be
    // read (an unregistration carries only the key hash) passes: the reader's listener refuses
    // and counts what it cannot convert, and an instance gone is freed once taken.
    if (payload.length == 0 ||
        !type_.deserialize(const_cast<SerializedPayload*>(&payload), &sample) ||
        !from_idl(sample, message).ok()) {
      return true;
    }
    if (filter_.accepted.count(instance_key(message)) != 0) return true;
    if (filter_.rejected) filter_.rejected(instance_key(message));
    return false;
  }

 private:
  KeyFilter filter_;
  mutable std::mutex mutex_;  // the receive threads of several writers may evaluate at once
  mutable typename TopicTraits<Msg>::PubSubType type_;
};

// Registered once on a participant (under kKeyFilterClass), it lives as long as the participant.
class KeyFilterFactory final : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  // The filter the next ContentFilteredTopic of `expression` gets (the caller makes one topic at
  // a time).
  void expect(std::string expression, eprosima::fastdds::dds::IContentFilter* filter) {
    const std::lock_guard<std::mutex> lock(mutex_);
    expected_expression_ = std::move(expression);
    expected_ = filter;
  }

  ReturnCode_t create_content_filter(const char*, const char*,
                                     const eprosima::fastdds::dds::TopicDataType*,
                                     const char* filter_expression, const ParameterSeq&,
                                     eprosima::fastdds::dds::IContentFilter*& filter) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (expected_ == nullptr || expected_expression_ != filter_expression) {
      return ReturnCode_t::RETCODE_UNSUPPORTED;  // a writer's request: no writer-side filtering
    }
    filter = expected_;
    expected_ = nullptr;
    return ReturnCode_t::RETCODE_OK;
  }
  // The subscription owns its filter and frees it after its ContentFilteredTopic.
  ReturnCode_t delete_content_filter(const char*,
                                     eprosima::fastdds::dds::IContentFilter*) override {
    return ReturnCode_t::RETCODE_OK;
  }

 private:
  std::mutex mutex_;
  std::string expected_expression_;
  eprosima::fastdds::dds::IContentFilter* expected_ = nullptr;
};

}  // namespace mwd::transport::fastdds
