#include "payload_type.hpp"

#include <cstring>

#include "mwd/idl/attitudePubSubTypes.h"
#include "mwd/idl/mag_calibrationPubSubTypes.h"
#include "mwd/idl/raw_samplePubSubTypes.h"
#include "mwd/idl/rig_depthPubSubTypes.h"
#include "mwd/idl/service_healthPubSubTypes.h"
#include "mwd/idl/survey_stationPubSubTypes.h"

namespace mwd::recorder::dds_detail {

namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::dds::TopicDataType;

std::unique_ptr<TopicDataType> make_rig_type(const std::string& type_name) {
  if (type_name == "mwd::idl::RawSample") return std::make_unique<idl::RawSamplePubSubType>();
  if (type_name == "mwd::idl::Attitude") return std::make_unique<idl::AttitudePubSubType>();
  if (type_name == "mwd::idl::MagCalibration") {
    return std::make_unique<idl::MagCalibrationPubSubType>();
  }
  if (type_name == "mwd::idl::SurveyStation") {
    return std::make_unique<idl::SurveyStationPubSubType>();
  }
  if (type_name == "mwd::idl::ServiceHealth") {
    return std::make_unique<idl::ServiceHealthPubSubType>();
  }
  if (type_name == "mwd::idl::RigDepth") return std::make_unique<idl::RigDepthPubSubType>();
  return nullptr;
}

PayloadType::PayloadType(std::unique_ptr<TopicDataType> rig_type) : rig_type_(std::move(rig_type)) {
  setName(rig_type_->getName());
  // The rig's bound: payload pools are sized from it.
  m_typeSize = rig_type_->m_typeSize;
  m_isGetKeyDefined = rig_type_->m_isGetKeyDefined;
}

bool PayloadType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto* sample = static_cast<const Payload*>(data);
  const auto size = static_cast<std::uint32_t>(sample->bytes.size());
  if (size < 4 || payload->max_size < size) return false;  // no encapsulation header, or too big
  std::memcpy(payload->data, sample->bytes.data(), size);
  payload->length = size;
  // The header's second byte says the byte order (0 big, 1 little endian).
  payload->encapsulation = (sample->bytes[1] & 1) != 0 ? CDR_LE : CDR_BE;
  return true;
}

bool PayloadType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<Payload*>(data);
  sample->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> PayloadType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<std::uint32_t>(static_cast<const Payload*>(data)->bytes.size());
  return [size] { return size; };
}

void* PayloadType::createData() {
  return new Payload();
}

void PayloadType::deleteData(void* data) {
  delete static_cast<Payload*>(data);
}

bool PayloadType::getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  const auto* sample = static_cast<const Payload*>(data);
  rtps::SerializedPayload_t copy(static_cast<std::uint32_t>(sample->bytes.size()));
  std::memcpy(copy.data, sample->bytes.data(), sample->bytes.size());
  copy.length = static_cast<std::uint32_t>(sample->bytes.size());
  const std::lock_guard<std::mutex> lock(key_mutex_);
  void* decoded = rig_type_->createData();
  bool ok = false;
  try {
    // fastcdr throws on a payload too short for the type; no exception may reach Fast DDS.
    ok = rig_type_->deserialize(&copy, decoded) && rig_type_->getKey(decoded, handle, force_md5);
  } catch (...) {
    ok = false;
  }
  rig_type_->deleteData(decoded);
  return ok;
}

}  // namespace mwd::recorder::dds_detail
