#include "mwd/acquisition/hardware_source.hpp"

#include <cstdio>

#include "mwd/drivers/linux_bus.hpp"
#include "mwd/runtime/clock.hpp"

namespace mwd::acquisition {

HardwareSource::HardwareSource(std::unique_ptr<drivers::SpiBus> spi,
                               std::unique_ptr<drivers::I2cBus> i2c, std::string tool_id,
                               WallClock clock)
    : spi_(std::move(spi)),
      i2c_(std::move(i2c)),
      inclinometer_(*spi_),
      magnetometer_(*i2c_),
      tool_id_(std::move(tool_id)),
      clock_(clock ? std::move(clock) : WallClock{runtime::wall_clock_ns}) {}

core::Result<std::unique_ptr<HardwareSource>> HardwareSource::create(
    std::unique_ptr<drivers::SpiBus> spi, std::unique_ptr<drivers::I2cBus> i2c,
    const HardwareConfig& config, WallClock clock) {
  if (config.tool_id.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "hardware.tool_id must not be empty"};
  }
  auto source = std::unique_ptr<HardwareSource>(
      new HardwareSource(std::move(spi), std::move(i2c), config.tool_id, std::move(clock)));
  if (core::Status st = source->inclinometer_.init(); !st.ok()) return st;
  if (core::Status st = source->magnetometer_.init({config.rate_hz, config.gain}); !st.ok()) {
    return st;
  }
  return source;
}

core::Result<std::unique_ptr<HardwareSource>> HardwareSource::open(const HardwareConfig& config) {
  // Checked before any device is touched, so a bad config never half-initialises a sensor.
  if (auto rate = drivers::hmc5843::rate_code_for(config.rate_hz); !rate.ok()) return rate.status();
  if (auto gain = drivers::hmc5843::counts_per_gauss(config.gain); !gain.ok()) return gain.status();
  drivers::SpiOptions spi_options;
  spi_options.device = config.spi_device;
  spi_options.speed_hz = config.spi_speed_hz;
  auto spi = drivers::open_spi_bus(spi_options);
  if (!spi.ok()) return spi.status();
  auto i2c = drivers::open_i2c_bus(config.i2c_device, config.i2c_address);
  if (!i2c.ok()) return i2c.status();
  return create(std::move(spi).value(), std::move(i2c).value(), config);
}

core::Result<std::optional<transport::RawSampleMsg>> HardwareSource::read(
    std::uint64_t sequence, std::int64_t /*tick_wall_ns*/) {
  const std::int64_t t_ns = clock_();
  auto incl = inclinometer_.read_sample();
  if (!incl.ok()) return incl.status();
  auto mag = magnetometer_.read_sample();
  if (!mag.ok()) return mag.status();

  transport::RawSampleMsg msg;
  msg.tool_id = tool_id_;
  msg.sequence = sequence;
  msg.t_sample_ns = t_ns;
  msg.gravity_sensor = transport::GravitySensor::kInclinometer;
  msg.alpha_x_deg = incl->x_inclination_deg;
  msg.alpha_y_deg = incl->y_inclination_deg;
  msg.inclinometer_status = incl->sensor_status();
  msg.temperature_c = incl->temperature_c;
  for (std::size_t axis = 0; axis < 3; ++axis) msg.mag_counts[axis] = mag->counts[axis];
  msg.mag_counts_per_gauss = mag->counts_per_gauss;
  msg.magnetometer_status = mag->sensor_status();

  if (!incl->new_data) ++stale_inclinometer_;
  if (!mag->ready) ++stale_magnetometer_;
  if (incl->alarm) {
    ++inclinometer_alarms_;
    last_status_ = incl->status;
  }
  if (mag->any_overflow()) ++magnetometer_overflows_;
  return std::optional<transport::RawSampleMsg>{std::move(msg)};
}

std::string HardwareSource::detail() const {
  char text[200];
  std::snprintf(text, sizeof text,
                "adis16209 stale=%llu alarms=%llu last_status=0x%04X; hmc5843 stale=%llu "
                "overflows=%llu",
                static_cast<unsigned long long>(stale_inclinometer_),
                static_cast<unsigned long long>(inclinometer_alarms_), last_status_,
                static_cast<unsigned long long>(stale_magnetometer_),
                static_cast<unsigned long long>(magnetometer_overflows_));
  return text;
}

}  // namespace mwd::acquisition
