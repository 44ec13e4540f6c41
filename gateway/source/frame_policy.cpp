#include "mwd/gateway/frame_policy.hpp"

#include <cmath>
#include <cstdio>

namespace mwd::gateway {
namespace {

FrameDecision refuse(std::string reason) {
  FrameDecision decision;
  decision.reason = std::move(reason);
  return decision;
}

}  // namespace

FrameDecision decide_frame(const transport::AttitudeMsg& attitude, const FramePolicy& policy) {
  const std::uint32_t qc = attitude.qc;
  if (qc & ~kQcKnownMask) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%X", qc & ~kQcKnownMask);
    return refuse(std::string("unknown QC bits ") + text);
  }
  const std::uint32_t kind_undefined = attitude.toolface_kind == 1
                                           ? core::kQcMagneticToolfaceUndefined
                                           : core::kQcGravityToolfaceUndefined;
  const std::uint32_t refusing = core::kQcInvalidatingMask | core::kQcMagneticInvalidatingMask |
                                 core::kQcAzimuthUndefined | kind_undefined |
                                 (policy.reject_suspect ? kQcSuspectMask : 0u);
  if (qc & refusing) return refuse("qc " + core::qc_to_string(qc & refusing));
  if (!std::isfinite(attitude.inclination_deg)) return refuse("inclination undefined");
  if (!std::isfinite(attitude.azimuth_magnetic_deg)) return refuse("magnetic azimuth undefined");
  if (!std::isfinite(attitude.toolface_deg)) return refuse("toolface undefined");

  const core::Result<core::LegacyFrameBytes> frame = core::encode_legacy_frame(
      {attitude.inclination_deg, attitude.azimuth_magnetic_deg, attitude.toolface_deg},
      policy.header);
  if (!frame.ok()) return refuse(frame.status().message());
  FrameDecision decision;
  decision.frame = *frame;
  if (qc & kQcSuspectMask) {
    decision.suspect = true;
    decision.reason = "qc " + core::qc_to_string(qc & kQcSuspectMask);
  }
  return decision;
}

bool too_old_to_frame(const transport::ReceiveInfo& info, std::chrono::milliseconds max_age) {
  if (max_age.count() <= 0) return false;
  const std::int64_t age_ns = info.reception_timestamp_ns - info.source_timestamp_ns;
  return age_ns > std::chrono::duration_cast<std::chrono::nanoseconds>(max_age).count();
}

}  // namespace mwd::gateway
