#include "mwd/drivers/adis16209.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace mwd::drivers {

namespace adis16209 {
double inclination_deg(std::uint16_t word) {
  return decode_signed14(word) * kInclinationDegPerLsb;
}
double acceleration_g(std::uint16_t word) {
  return decode_signed14(word) * kAccelerationMgPerLsb * 1e-3;
}
double supply_v(std::uint16_t word) {
  return decode_unsigned14(word) * kSupplyMvPerLsb * 1e-3;
}
double temperature_c(std::uint16_t word) {
  return 25.0 + (kTemperatureRawAt25C - decode_unsigned12(word)) * kTemperatureDegCPerLsb;
}
double rotation_deg(std::uint16_t word) {
  return std::fmod(decode_unsigned14(word) * kInclinationDegPerLsb, 360.0);
}
}  // namespace adis16209

namespace {
// A 3.3 V part: anything outside this window is no device, or a broken supply.
constexpr double kMinPlausibleSupplyV = 2.9;
constexpr double kMaxPlausibleSupplyV = 3.7;
}  // namespace

core::Result<std::vector<std::uint16_t>> Adis16209::read_registers(
    const std::vector<std::uint8_t>& addresses) {
  std::vector<std::uint16_t> values;
  values.reserve(addresses.size());
  // One extra word clocks out the last register; reading FLASH_CNT (0x00) is harmless.
  for (std::size_t i = 0; i <= addresses.size(); ++i) {
    const std::uint16_t command =
        i < addresses.size() ? adis16209::read_command(addresses[i]) : std::uint16_t{0};
    auto rx = bus_.transfer_word(command);
    if (!rx.ok()) return rx.status();
    if (i > 0) values.push_back(rx.value());  // the first word returns the previous command's
  }
  return values;
}

core::Result<std::uint16_t> Adis16209::read_register(std::uint8_t address) {
  auto values = read_registers({address});
  if (!values.ok()) return values.status();
  return values.value()[0];
}

core::Status Adis16209::clear_status() {
  auto rx = bus_.transfer_word(
      adis16209::write_command(adis16209::kGlobCmd, adis16209::kGlobCmdClearStatus));
  return rx.ok() ? core::Status{} : rx.status();
}

core::Status Adis16209::init() {
  auto words = read_registers({adis16209::kSupplyOut, adis16209::kStatus});
  if (!words.ok()) return words.status();
  supply_v_ = adis16209::supply_v(words.value()[0]);
  if (!(supply_v_ >= kMinPlausibleSupplyV && supply_v_ <= kMaxPlausibleSupplyV)) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "ADIS16209: no plausible device answer (SUPPLY_OUT 0x%04X = %.3f V, "
                  "expected %.1f..%.1f V): check wiring, chip select and SPI mode 3",
                  words.value()[0], supply_v_, kMinPlausibleSupplyV, kMaxPlausibleSupplyV);
    return {core::StatusCode::kIoError, text};
  }
  return {};
}

core::Result<Adis16209Sample> Adis16209::read_sample() {
  auto words = read_registers({adis16209::kXInclOut, adis16209::kYInclOut, adis16209::kTempOut});
  if (!words.ok()) return words.status();
  const auto& w = words.value();
  Adis16209Sample sample;
  sample.x_inclination_deg = adis16209::inclination_deg(w[0]);
  sample.y_inclination_deg = adis16209::inclination_deg(w[1]);
  sample.temperature_c = adis16209::temperature_c(w[2]);
  sample.new_data = (w[0] & adis16209::kNewDataBit) && (w[1] & adis16209::kNewDataBit);
  sample.alarm = ((w[0] | w[1] | w[2]) & adis16209::kErrorAlarmBit) != 0;
  if (sample.alarm) {
    auto status = read_register(adis16209::kStatus);
    if (!status.ok()) return status.status();
    sample.status = status.value();
  }
  return sample;
}

}  // namespace mwd::drivers
