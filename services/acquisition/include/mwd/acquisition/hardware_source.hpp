#pragma once
// The real tool: the ADIS16209 on SPI and the HMC5843 on I2C, read once per tick.
//
// Values are published in the sensors' own axes (mounting is applied by the solver's
// configuration); t_sample_ns is the wall clock when the read began.
//
// Failures: open() fails (kIoError) when /dev/spidevB.C or /dev/i2c-N is missing or a sensor
// does not answer its identification/plausibility check, (kInvalidArgument) for a rate above
// the HMC5843's 50 Hz, an SPI speed above 1 MHz or a gain outside 0..7. read() fails
// (kIoError) on a bus error.

#include <functional>
#include <memory>
#include <string>

#include "mwd/acquisition/sample_source.hpp"
#include "mwd/drivers/adis16209.hpp"
#include "mwd/drivers/bus.hpp"
#include "mwd/drivers/hmc5843.hpp"

namespace mwd::acquisition {

struct HardwareConfig {
  std::string spi_device = "/dev/spidev0.0";
  std::uint32_t spi_speed_hz = 1000000;
  std::string i2c_device = "/dev/i2c-1";
  int i2c_address = drivers::hmc5843::kDefaultAddress;
  std::string tool_id = "tool-1";
  double rate_hz = 10.0;
  int gain = drivers::hmc5843::kDefaultGain;
};

class HardwareSource final : public SampleSource {
 public:
  using WallClock = std::function<std::int64_t()>;

  // Opens both devices and initialises both sensors at rate_hz.
  static core::Result<std::unique_ptr<HardwareSource>> open(const HardwareConfig& config);
  // On buses already open (tests hand in fakes).
  static core::Result<std::unique_ptr<HardwareSource>> create(std::unique_ptr<drivers::SpiBus> spi,
                                                              std::unique_ptr<drivers::I2cBus> i2c,
                                                              const HardwareConfig& config,
                                                              WallClock clock = {});

  const std::string& tool_id() const override { return tool_id_; }
  core::Result<std::optional<transport::RawSampleMsg>> read(std::uint64_t sequence,
                                                            std::int64_t tick_wall_ns) override;
  std::string detail() const override;

 private:
  HardwareSource(std::unique_ptr<drivers::SpiBus> spi, std::unique_ptr<drivers::I2cBus> i2c,
                 std::string tool_id, WallClock clock);

  std::unique_ptr<drivers::SpiBus> spi_;
  std::unique_ptr<drivers::I2cBus> i2c_;
  drivers::Adis16209 inclinometer_;
  drivers::Hmc5843 magnetometer_;
  std::string tool_id_;
  WallClock clock_;
  std::uint64_t stale_inclinometer_ = 0;
  std::uint64_t stale_magnetometer_ = 0;
  std::uint64_t inclinometer_alarms_ = 0;
  std::uint64_t magnetometer_overflows_ = 0;
  std::uint16_t last_status_ = 0;
};

}  // namespace mwd::acquisition
