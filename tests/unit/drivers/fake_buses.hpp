#pragma once
// Fake buses for the driver tests: they record every transfer and answer like the device's
// register map would (the ADIS16209's reply to a word is the register named by the previous
// word; the HMC5843 reads consecutive registers from the pointer).

#include <cstdint>
#include <map>
#include <vector>

#include "mwd/drivers/bus.hpp"

namespace mwd::drivers::test {

class FakeAdisBus final : public SpiBus {
 public:
  std::map<std::uint8_t, std::uint16_t> registers;  // by (even) register address
  std::vector<std::uint16_t> sent;                  // every word, in order
  std::vector<std::uint16_t> replies;               // every word clocked back
  int fail_at_word = -1;                            // index of a transfer that fails

  core::Result<std::uint16_t> transfer_word(std::uint16_t tx) override {
    if (static_cast<int>(sent.size()) == fail_at_word) {
      sent.push_back(tx);
      return core::Status{core::StatusCode::kIoError, "fake SPI failure"};
    }
    sent.push_back(tx);
    std::uint16_t reply = 0;
    if (previous_is_read_) {
      const auto it = registers.find(previous_address_);
      reply = it == registers.end() ? 0 : it->second;
    }
    previous_is_read_ = (tx & 0x8000) == 0;
    previous_address_ = static_cast<std::uint8_t>((tx >> 8) & 0x7F);
    replies.push_back(reply);
    return reply;
  }

  core::Result<std::vector<std::uint8_t>> transfer_bytes(
      const std::vector<std::uint8_t>& tx) override {
    return std::vector<std::uint8_t>(tx.size(), 0);
  }

 private:
  bool previous_is_read_ = false;
  std::uint8_t previous_address_ = 0;
};

class FakeI2cBus final : public I2cBus {
 public:
  struct Op {
    bool write = false;
    std::uint8_t reg = 0;
    std::uint8_t value = 0;  // write
    std::size_t count = 0;   // read
    bool operator==(const Op& o) const {
      return write == o.write && reg == o.reg && value == o.value && count == o.count;
    }
  };
  static Op write_op(std::uint8_t reg, std::uint8_t value) { return {true, reg, value, 0}; }
  static Op read_op(std::uint8_t reg, std::size_t count) { return {false, reg, 0, count}; }

  std::map<std::uint8_t, std::uint8_t> registers;
  std::vector<Op> ops;
  bool fail = false;

  core::Status write_register(std::uint8_t reg, std::uint8_t value) override {
    ops.push_back(write_op(reg, value));
    if (fail) return {core::StatusCode::kIoError, "fake I2C failure"};
    registers[reg] = value;
    return {};
  }

  core::Result<std::vector<std::uint8_t>> read_registers(std::uint8_t reg,
                                                         std::size_t count) override {
    ops.push_back(read_op(reg, count));
    if (fail) return core::Status{core::StatusCode::kIoError, "fake I2C failure"};
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = 0; i < count; ++i) {
      const auto it = registers.find(static_cast<std::uint8_t>(reg + i));
      bytes.push_back(it == registers.end() ? 0 : it->second);
    }
    return bytes;
  }

  // An HMC5843 that identifies itself and has data ready.
  void set_identity(char a = 'H', char b = '4', char c = '3') {
    registers[10] = static_cast<std::uint8_t>(a);
    registers[11] = static_cast<std::uint8_t>(b);
    registers[12] = static_cast<std::uint8_t>(c);
    registers[9] = 0x01;  // RDY
  }
  void set_counts(int x, int y, int z) {
    const int values[3] = {x, y, z};
    for (int axis = 0; axis < 3; ++axis) {
      const auto raw = static_cast<std::uint16_t>(values[axis]);
      registers[static_cast<std::uint8_t>(3 + 2 * axis)] = static_cast<std::uint8_t>(raw >> 8);
      registers[static_cast<std::uint8_t>(4 + 2 * axis)] = static_cast<std::uint8_t>(raw);
    }
  }
};

}  // namespace mwd::drivers::test
