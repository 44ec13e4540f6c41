#pragma once
// SpiBus and I2cBus on the Linux userspace interfaces: spidev (ioctl SPI_IOC_MESSAGE) and
// i2c-dev (ioctl I2C_SLAVE, then read/write). The kernel headers stay in the .cpp file.
//
// Failures: open_* fails with kIoError naming the node when it is missing or cannot be opened
// (a missing /dev/spidevB.C usually means the spidev overlay is not enabled), and with
// kInvalidArgument for a speed above the limit or an address outside 0x03..0x77. Transfers
// fail with kIoError and the errno text.

#include <cstdint>
#include <memory>
#include <string>

#include "mwd/drivers/bus.hpp"

namespace mwd::drivers {

struct SpiOptions {
  std::string device = "/dev/spidev0.0";
  // The ADIS16209 allows up to 2.5 MHz; 1 MHz leaves margin on a long tool harness.
  std::uint32_t speed_hz = 1000000;
  std::uint8_t mode = 3;  // CPOL = 1, CPHA = 1: what the ADIS16209 needs
  // Chip select high time after each frame; the ADIS16209 needs a stall between words.
  std::uint16_t stall_us = 40;
};

inline constexpr std::uint32_t kMaxSpiSpeedHz = 1000000;

core::Result<std::unique_ptr<SpiBus>> open_spi_bus(const SpiOptions& options);

core::Result<std::unique_ptr<I2cBus>> open_i2c_bus(const std::string& device, int address);

}  // namespace mwd::drivers
