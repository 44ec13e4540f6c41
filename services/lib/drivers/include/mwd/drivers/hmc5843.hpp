#pragma once
// Honeywell HMC5843 three-axis magnetometer, at register level over I2cBus.
//
// Datasheet facts used (Honeywell HMC5843; the Linux IIO driver hmc5843_core.c agrees):
// - I2C 7-bit address 0x1E. The register pointer auto-increments on reads.
// - 0 Configuration A: bits 4:2 data output rate 0..6 = 0.5, 1, 2, 5, 10 (default), 20,
//   50 Hz (7 reserved); bits 1:0 measurement mode 0 normal, 1 positive bias, 2 negative
//   bias (3 reserved).
// - 1 Configuration B: bits 7:5 gain, range and counts per gauss:
//     0 +-0.7 Ga 1620 | 1 +-1.0 Ga 1300 (default) | 2 +-1.5 Ga 970 | 3 +-2.0 Ga 780
//     4 +-3.2 Ga 530  | 5 +-3.8 Ga 460            | 6 +-4.5 Ga 390 | 7 +-6.5 Ga 280
// - 2 Mode: bits 1:0 0 continuous, 1 single, 2 idle, 3 sleep.
// - 3..8 data X MSB, X LSB, Y MSB, Y LSB, Z MSB, Z LSB (X, Y, Z: the later HMC5883L orders
//   them X, Z, Y). 16-bit two's complement, valid -2048..2047; -4096 (0xF000) on overflow.
//   Reading all six in one transaction releases the data lock.
// - 9 Status: bit 0 RDY (new data in all six registers), bit 1 LOCK (some but not all of
//   them read since the last update), bit 2 REN (regulator enabled).
// - 10..12 identification: 'H', '4', '3'.
//
// Choices:
// - An axis reading -4096, or any value outside -2048..2047 (not a valid output), flags the
//   sample core::kMagnetometerOverflow; the raw counts are kept so the axis can be told.
// - RDY clear at a read: the data are the previous measurement, still valid; kept and counted
//   (`ready` false), as for the ADIS16209's ND bit.
//
// Failures: bus errors (kIoError); init() fails (kIoError) on a wrong identification, naming
// the three bytes read, and (kInvalidArgument) on a rate above 50 Hz or a gain outside 0..7.

#include <array>
#include <cstdint>

#include "mwd/core/sensor_reading.hpp"
#include "mwd/drivers/bus.hpp"

namespace mwd::drivers {

namespace hmc5843 {
inline constexpr int kDefaultAddress = 0x1E;
inline constexpr std::uint8_t kConfigA = 0;
inline constexpr std::uint8_t kConfigB = 1;
inline constexpr std::uint8_t kMode = 2;
inline constexpr std::uint8_t kDataXMsb = 3;
inline constexpr std::uint8_t kStatus = 9;
inline constexpr std::uint8_t kIdA = 10;

inline constexpr std::uint8_t kModeContinuous = 0;
inline constexpr std::uint8_t kStatusReady = 1u << 0;
inline constexpr std::uint8_t kStatusLock = 1u << 1;

inline constexpr double kMaxRateHz = 50.0;
inline constexpr int kDefaultGain = 1;
inline constexpr std::array<double, 7> kRatesHz{0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0};
inline constexpr std::array<double, 8> kCountsPerGauss{1620, 1300, 970, 780, 530, 460, 390, 280};
inline constexpr std::array<double, 8> kRangeGauss{0.7, 1.0, 1.5, 2.0, 3.2, 3.8, 4.5, 6.5};
// The valid output of an axis, and what it reads on overflow.
inline constexpr int kMinCount = -2048;
inline constexpr int kMaxCount = 2047;
inline constexpr int kOverflowCount = -4096;

// The slowest output rate code at or above rate_hz (so every sample is a new measurement).
// Fails (kInvalidArgument) for rate_hz <= 0 or above 50 Hz.
core::Result<std::uint8_t> rate_code_for(double rate_hz);
// Fails (kInvalidArgument) for a gain outside 0..7.
core::Result<double> counts_per_gauss(int gain);

// A data register pair (MSB, LSB) as 16-bit two's complement.
constexpr int decode_be16(std::uint8_t msb, std::uint8_t lsb) {
  const int raw = (msb << 8) | lsb;
  return raw >= 0x8000 ? raw - 0x10000 : raw;
}
}  // namespace hmc5843

struct Hmc5843Config {
  double rate_hz = 10.0;
  int gain = hmc5843::kDefaultGain;
};

struct Hmc5843Sample {
  std::array<int, 3> counts{0, 0, 0};  // x, y, z
  std::array<bool, 3> overflow{false, false, false};
  bool ready = true;  // RDY was set before the read
  double counts_per_gauss = 1300.0;

  bool any_overflow() const { return overflow[0] || overflow[1] || overflow[2]; }
  std::uint32_t sensor_status() const {
    return any_overflow() ? core::kMagnetometerOverflow : core::kSensorOk;
  }
};

class Hmc5843 {
 public:
  explicit Hmc5843(I2cBus& bus) : bus_(bus) {}

  // Checks the identification, then writes Config A (rate, normal measurement), Config B
  // (gain) and Mode (continuous), in that order.
  core::Status init(const Hmc5843Config& config);
  // Reads Status (register 9), then the six data registers in one transaction.
  core::Result<Hmc5843Sample> read_sample();

  double counts_per_gauss() const { return counts_per_gauss_; }

 private:
  I2cBus& bus_;
  double counts_per_gauss_ = hmc5843::kCountsPerGauss[hmc5843::kDefaultGain];
};

}  // namespace mwd::drivers
