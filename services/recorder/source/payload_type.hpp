#pragma once
// A Fast DDS type that carries serialized payloads verbatim: deserialize copies the received
// bytes (encapsulation header included), serialize writes recorded bytes back unchanged. It is
// registered under the rig's type name, so it matches the rig's endpoints. Instance keys come
// from the rig's generated type support (deserialize, then getKey): only a rig type can be
// keyed, which is why the replayer refuses other types.
//
// Nothing here throws; a payload the rig's type cannot decode makes getKey return false (the
// write fails and is counted by the caller).

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace mwd::recorder::dds_detail {

struct Payload {
  std::vector<std::uint8_t> bytes;
};

// The rig's generated type support for a type name; null for a type the rig does not have.
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_rig_type(const std::string& type_name);

class PayloadType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  // rig_type: the generated type support of the same name (sizes and keys).
  explicit PayloadType(std::unique_ptr<eprosima::fastdds::dds::TopicDataType> rig_type);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
  bool is_bounded() const override { return false; }
  bool is_plain() const override { return false; }

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> rig_type_;
  // The generated getKey keeps its key buffer in the object: one caller at a time.
  std::mutex key_mutex_;
};

}  // namespace mwd::recorder::dds_detail
