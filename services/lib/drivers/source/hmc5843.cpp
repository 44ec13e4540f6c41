#include "mwd/drivers/hmc5843.hpp"

#include <cctype>
#include <cstdio>
#include <string>

namespace mwd::drivers {

namespace hmc5843 {
core::Result<std::uint8_t> rate_code_for(double rate_hz) {
  if (!(rate_hz > 0.0) || rate_hz > kMaxRateHz) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "HMC5843 rate " + std::to_string(rate_hz) +
                            " Hz is outside (0, 50] Hz (its fastest output rate is 50 Hz)"};
  }
  for (std::size_t code = 0; code < kRatesHz.size(); ++code) {
    if (kRatesHz[code] >= rate_hz) return static_cast<std::uint8_t>(code);
  }
  return static_cast<std::uint8_t>(kRatesHz.size() - 1);
}

core::Result<double> counts_per_gauss(int gain) {
  if (gain < 0 || gain >= static_cast<int>(kCountsPerGauss.size())) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "HMC5843 gain " + std::to_string(gain) + " is outside 0..7"};
  }
  return kCountsPerGauss[static_cast<std::size_t>(gain)];
}
}  // namespace hmc5843

namespace {
std::string printable(std::uint8_t byte) {
  char text[16];
  if (std::isprint(byte)) {
    std::snprintf(text, sizeof text, "'%c'", byte);
  } else {
    std::snprintf(text, sizeof text, "0x%02X", byte);
  }
  return text;
}
}  // namespace

core::Status Hmc5843::init(const Hmc5843Config& config) {
  auto rate = hmc5843::rate_code_for(config.rate_hz);
  if (!rate.ok()) return rate.status();
  auto gain = hmc5843::counts_per_gauss(config.gain);
  if (!gain.ok()) return gain.status();

  auto id = bus_.read_registers(hmc5843::kIdA, 3);
  if (!id.ok()) return id.status();
  const auto& b = id.value();
  if (b.size() != 3 || b[0] != 'H' || b[1] != '4' || b[2] != '3') {
    std::string got;
    for (std::uint8_t byte : b) got += (got.empty() ? "" : " ") + printable(byte);
    return {core::StatusCode::kIoError, "HMC5843: identification registers 10..12 read " + got +
                                            ", expected 'H' '4' '3' (wrong part or address?)"};
  }
  const auto config_a = static_cast<std::uint8_t>(rate.value() << 2);  // measurement: normal
  const auto config_b = static_cast<std::uint8_t>(config.gain << 5);
  for (const auto& [reg, value] :
       {std::pair<std::uint8_t, std::uint8_t>{hmc5843::kConfigA, config_a},
        {hmc5843::kConfigB, config_b},
        {hmc5843::kMode, hmc5843::kModeContinuous}}) {
    core::Status written = bus_.write_register(reg, value);
    if (!written.ok()) return written;
  }
  counts_per_gauss_ = gain.value();
  return {};
}

core::Result<Hmc5843Sample> Hmc5843::read_sample() {
  auto status = bus_.read_registers(hmc5843::kStatus, 1);
  if (!status.ok()) return status.status();
  auto data = bus_.read_registers(hmc5843::kDataXMsb, 6);
  if (!data.ok()) return data.status();
  const auto& d = data.value();
  if (status.value().size() != 1 || d.size() != 6) {
    return core::Status{core::StatusCode::kIoError, "HMC5843: short read"};
  }
  Hmc5843Sample sample;
  sample.ready = (status.value()[0] & hmc5843::kStatusReady) != 0;
  sample.counts_per_gauss = counts_per_gauss_;
  for (std::size_t axis = 0; axis < 3; ++axis) {
    const int counts = hmc5843::decode_be16(d[2 * axis], d[2 * axis + 1]);
    sample.counts[axis] = counts;
    sample.overflow[axis] = counts < hmc5843::kMinCount || counts > hmc5843::kMaxCount;
  }
  return sample;
}

}  // namespace mwd::drivers
