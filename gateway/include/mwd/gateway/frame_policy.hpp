#pragma once
// Which attitudes may go out on the legacy line, and their frame. The 7-byte frame has no
// quality field: whatever it carries the host takes as a good reading, so
//   - never framed: an undefined inclination, magnetic azimuth or toolface (NaN), any
//     invalidating QC flag (non_finite, inclinometer_inconsistent, inclinometer_alarm,
//     gravity_out_of_range), a magnetic-invalidating flag (magnetometer_saturated,
//     field_missing), azimuth_undefined, the undefined flag of the toolface kind that is
//     reported (gravity_toolface_undefined for a gravity toolface, magnetic_toolface_undefined
//     for a magnetic one), a QC bit this build does not know, or a value the codec refuses;
//   - framed, counted as suspect: total_field_out_of_tolerance, dip_out_of_tolerance,
//     hemisphere_ambiguous, reference_unavailable (the field model has no value at the sample's
//     date: the magnetic angles exist but could not be checked). The angles exist and are the
//     solver's best; the legacy system never had QC, the log store keeps the flags. reject_suspect
//     = true keeps them off the line.
// An undefined toolface of the kind not reported (gravity_toolface_undefined at vertical, where
// the magnetic toolface is reported) does not stop a frame.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/transport/message_bus.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::gateway {

struct FramePolicy {
  std::uint8_t header = core::kDefaultLegacyHeader;
  bool reject_suspect = false;
};

struct FrameDecision {
  std::optional<core::LegacyFrameBytes> frame;  // empty: not to be framed
  bool suspect = false;                         // framed despite a suspect-magnetic flag
  std::string reason;                           // why not framed (or why suspect)
};

FrameDecision decide_frame(const transport::AttitudeMsg& attitude, const FramePolicy& policy);

// True when the attitude was written more than max_age before it was received (zero max_age:
// never). A reader that joins late gets the writer's kept history: it belongs in the log, not on
// the line, where it would claim to be a fresh reading. A source time ahead of the reception
// time (clock skew between hosts) is not old.
bool too_old_to_frame(const transport::ReceiveInfo& info, std::chrono::milliseconds max_age);

// QC bits that make the magnetic angles suspect but not absent.
inline constexpr std::uint32_t kQcSuspectMask =
    core::kQcTotalFieldOutOfTolerance | core::kQcDipOutOfTolerance | core::kQcHemisphereAmbiguous |
    core::kQcReferenceUnavailable;
// The QC bits this build knows; any other bit is treated as invalidating.
inline constexpr std::uint32_t kQcKnownMask = (core::kQcReferenceUnavailable << 1) - 1;

}  // namespace mwd::gateway
