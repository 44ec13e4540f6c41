#pragma once
// ADIS16209 dual-axis digital inclinometer/accelerometer, at register level over SpiBus.
//
// Datasheet facts used (Analog Devices ADIS16209; the Linux IIO driver adis16209.c agrees):
// - SPI mode 3 (CPOL = 1, CPHA = 1), 16-bit words, MSB first, chip select released between
//   words with a stall time between them. Up to 2.5 MHz; this project runs at most 1 MHz.
// - Read: send (address << 8) with bit 15 = 0; the register's 16 bits come back in the NEXT
//   word. A burst of reads is pipelined: word k+1 returns the register named by word k.
// - Write: bit 15 = 1, bits 14:8 the (byte) address, bits 7:0 the data byte.
// - Output registers (16-bit, the address of the low byte):
//     SUPPLY_OUT 0x02  14-bit unsigned, 0.30518 mV/LSB
//     XACCL_OUT  0x04  14-bit two's complement, 0.24414 mg/LSB
//     YACCL_OUT  0x06  14-bit two's complement, 0.24414 mg/LSB
//     AUX_ADC    0x08  12-bit unsigned, 0.6105 mV/LSB
//     TEMP_OUT   0x0A  12-bit unsigned, -0.47 degC/LSB, 25 degC at 1278 LSB:
//                      temperature = 25 + (1278 - raw) * 0.47
//     XINCL_OUT  0x0C  14-bit two's complement, 0.025 deg/LSB, +-90 deg
//     YINCL_OUT  0x0E  14-bit two's complement, 0.025 deg/LSB, +-90 deg
//     ROT_OUT    0x10  14 bits, 0.025 deg/LSB, vertical rotational position; decoded here as
//                      unsigned 0..360 deg (the IIO driver's comment says +-180: not used
//                      for attitude, so the ambiguity does not reach a solution)
//   In every *_OUT word bit 15 = ND (new data since the register was last read) and
//   bit 14 = EA (error/alarm active: the STATUS register says which).
// - STATUS 0x3C: bit 0 supply below 2.975 V, bit 1 supply above 3.625 V, bit 2 control
//   register (flash) update failed, bit 3 SPI communication failure, bit 5 self-test
//   (diagnostic) failure, bit 8 alarm 1, bit 9 alarm 2; other bits unused. (The bit order is
//   low-voltage first, as in the IIO driver; some summaries list it reversed.)
// - GLOB_CMD 0x3E (write): bit 1 factory calibration restore, bit 4 clear STATUS,
//   bit 7 software reset. This driver only ever writes bit 4.
//
// Choices:
// - EA set in any word of a sample: STATUS is read and kept in the sample, and the reading is
//   flagged core::kInclinometerAlarm (the alarms of ALM_CTRL are off by default, so EA means
//   an error). The solver then rejects the reading rather than report a suspect angle.
// - ND clear (stale): the word is still the sensor's latest valid output and re-reading in
//   the same tick cannot give a newer one, so the value is kept, `new_data` is false and the
//   source counts it (service health); the reading is not flagged.
//
// Failures: every call returns the bus Status (kIoError) when a transfer fails; init() fails
// (kIoError) when the supply reading is not a plausible 3.3 V (no device answering: a floating
// MISO reads 0xFFFF, a missing one 0x0000).

#include <array>
#include <cstdint>

#include "mwd/core/sensor_reading.hpp"
#include "mwd/drivers/bus.hpp"

namespace mwd::drivers {

namespace adis16209 {
inline constexpr std::uint8_t kSupplyOut = 0x02;
inline constexpr std::uint8_t kXAcclOut = 0x04;
inline constexpr std::uint8_t kYAcclOut = 0x06;
inline constexpr std::uint8_t kAuxAdc = 0x08;
inline constexpr std::uint8_t kTempOut = 0x0A;
inline constexpr std::uint8_t kXInclOut = 0x0C;
inline constexpr std::uint8_t kYInclOut = 0x0E;
inline constexpr std::uint8_t kRotOut = 0x10;
inline constexpr std::uint8_t kStatus = 0x3C;
inline constexpr std::uint8_t kGlobCmd = 0x3E;

inline constexpr std::uint16_t kNewDataBit = 1u << 15;
inline constexpr std::uint16_t kErrorAlarmBit = 1u << 14;

inline constexpr std::uint16_t kStatusSupplyLow = 1u << 0;
inline constexpr std::uint16_t kStatusSupplyHigh = 1u << 1;
inline constexpr std::uint16_t kStatusFlashUpdateFailed = 1u << 2;
inline constexpr std::uint16_t kStatusSpiFailure = 1u << 3;
inline constexpr std::uint16_t kStatusSelfTestFailed = 1u << 5;
inline constexpr std::uint16_t kStatusAlarm1 = 1u << 8;
inline constexpr std::uint16_t kStatusAlarm2 = 1u << 9;

inline constexpr std::uint8_t kGlobCmdClearStatus = 1u << 4;

inline constexpr double kInclinationDegPerLsb = 0.025;
inline constexpr double kAccelerationMgPerLsb = 0.24414;
inline constexpr double kSupplyMvPerLsb = 0.30518;
inline constexpr double kTemperatureDegCPerLsb = 0.47;  // negative slope
inline constexpr int kTemperatureRawAt25C = 1278;

// The word that reads register `address` (its data come back in the next word).
constexpr std::uint16_t read_command(std::uint8_t address) {
  return static_cast<std::uint16_t>((address & 0x7F) << 8);
}
// The word that writes one byte to register `address`.
constexpr std::uint16_t write_command(std::uint8_t address, std::uint8_t value) {
  return static_cast<std::uint16_t>(0x8000u | ((address & 0x7Fu) << 8) | value);
}

// Two's complement of the low 14 bits (sign bit 13): -8192..8191.
constexpr int decode_signed14(std::uint16_t word) {
  const int raw = word & 0x3FFF;
  return (raw & 0x2000) ? raw - 0x4000 : raw;
}
constexpr int decode_unsigned14(std::uint16_t word) {
  return word & 0x3FFF;
}
constexpr int decode_unsigned12(std::uint16_t word) {
  return word & 0x0FFF;
}

double inclination_deg(std::uint16_t word);
double acceleration_g(std::uint16_t word);
double supply_v(std::uint16_t word);
double temperature_c(std::uint16_t word);
double rotation_deg(std::uint16_t word);
}  // namespace adis16209

struct Adis16209Sample {
  double x_inclination_deg = 0.0;
  double y_inclination_deg = 0.0;
  double temperature_c = 0.0;
  bool new_data = true;      // ND set on both inclination words
  bool alarm = false;        // EA set on any word read
  std::uint16_t status = 0;  // STATUS, read only when alarm is set

  core::InclinometerAngles angles() const { return {x_inclination_deg, y_inclination_deg}; }
  std::uint32_t sensor_status() const { return alarm ? core::kInclinometerAlarm : core::kSensorOk; }
};

class Adis16209 {
 public:
  explicit Adis16209(SpiBus& bus) : bus_(bus) {}

  // Reads SUPPLY_OUT and STATUS: fails unless a device answers with a plausible supply.
  core::Status init();
  // XINCL_OUT, YINCL_OUT, TEMP_OUT in one pipelined burst (4 words); STATUS when EA is set.
  core::Result<Adis16209Sample> read_sample();
  core::Result<std::uint16_t> read_register(std::uint8_t address);
  // Reads the registers in order, pipelined: addresses.size() + 1 words on the bus.
  core::Result<std::vector<std::uint16_t>> read_registers(
      const std::vector<std::uint8_t>& addresses);
  core::Status clear_status();

  double supply_v() const { return supply_v_; }

 private:
  SpiBus& bus_;
  double supply_v_ = 0.0;
};

}  // namespace mwd::drivers
