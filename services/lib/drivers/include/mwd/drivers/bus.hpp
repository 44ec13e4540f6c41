#pragma once
// The two small bus seams the sensor drivers talk through. Drivers see nothing of Linux;
// LinuxSpiBus / LinuxI2cBus (linux_bus.hpp) implement them on spidev and i2c-dev, and unit
// tests implement them with a fake that records every transfer.
//
// Failures: every call returns a Status (kIoError) when the transfer did not happen; the
// message names the device and the errno text.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::drivers {

// A full-duplex SPI device. Each call is one chip-select frame: the chip select is asserted
// for the whole call and released after it (the ADIS16209 needs it released between words).
class SpiBus {
 public:
  virtual ~SpiBus() = default;
  // One 16-bit word, most significant byte first on the wire; returns the word clocked in.
  virtual core::Result<std::uint16_t> transfer_word(std::uint16_t tx) = 0;
  // Bytes in order; returns as many bytes as were sent.
  virtual core::Result<std::vector<std::uint8_t>> transfer_bytes(
      const std::vector<std::uint8_t>& tx) = 0;
};

// An I2C device at one 7-bit address (the address is fixed when the bus is opened).
class I2cBus {
 public:
  virtual ~I2cBus() = default;
  // Writes one 8-bit register: the bytes [reg, value] in one write.
  virtual core::Status write_register(std::uint8_t reg, std::uint8_t value) = 0;
  // Sets the register pointer to reg, then reads count bytes (the device auto-increments).
  virtual core::Result<std::vector<std::uint8_t>> read_registers(std::uint8_t reg,
                                                                 std::size_t count) = 0;
};

}  // namespace mwd::drivers
