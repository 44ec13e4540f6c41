#include "mwd/drivers/linux_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mwd::drivers {
namespace {

core::Status io_error(const std::string& what, int err) {
  return {core::StatusCode::kIoError, what + ": " + std::strerror(err)};
}

core::Status open_error(const std::string& kind, const std::string& device, int err) {
  if (err == ENOENT) {
    return {core::StatusCode::kIoError,
            kind + " device " + device + " does not exist (is the " +
                (kind == "SPI" ? std::string("spidev") : std::string("i2c-dev")) +
                " driver loaded and the bus enabled?)"};
  }
  return io_error("cannot open " + kind + " device " + device, err);
}

// Owns a file descriptor; closes it once.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

class LinuxSpiBus final : public SpiBus {
 public:
  LinuxSpiBus(int fd, SpiOptions options) : fd_(fd), options_(std::move(options)) {}

  core::Result<std::uint16_t> transfer_word(std::uint16_t tx) override {
    auto rx = transfer_bytes({static_cast<std::uint8_t>(tx >> 8), static_cast<std::uint8_t>(tx)});
    if (!rx.ok()) return rx.status();
    return static_cast<std::uint16_t>((rx.value()[0] << 8) | rx.value()[1]);
  }

  core::Result<std::vector<std::uint8_t>> transfer_bytes(
      const std::vector<std::uint8_t>& tx) override {
    std::vector<std::uint8_t> rx(tx.size(), 0);
    if (tx.empty()) return rx;
    spi_ioc_transfer transfer{};
    transfer.tx_buf = reinterpret_cast<std::uintptr_t>(tx.data());
    transfer.rx_buf = reinterpret_cast<std::uintptr_t>(rx.data());
    transfer.len = static_cast<std::uint32_t>(tx.size());
    transfer.speed_hz = options_.speed_hz;
    transfer.bits_per_word = 8;
    transfer.delay_usecs = options_.stall_us;
    // One transfer per message: the chip select is released at its end.
    if (::ioctl(fd_.get(), SPI_IOC_MESSAGE(1), &transfer) < 0) {
      return io_error("SPI transfer on " + options_.device, errno);
    }
    return rx;
  }

 private:
  Fd fd_;
  SpiOptions options_;
};

class LinuxI2cBus final : public I2cBus {
 public:
  LinuxI2cBus(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}

  core::Status write_register(std::uint8_t reg, std::uint8_t value) override {
    const std::uint8_t bytes[2] = {reg, value};
    const ssize_t put = ::write(fd_.get(), bytes, sizeof bytes);
    if (put != static_cast<ssize_t>(sizeof bytes)) {
      return io_error("I2C write of register " + std::to_string(reg) + " on " + device_,
                      put < 0 ? errno : EIO);
    }
    return {};
  }

  core::Result<std::vector<std::uint8_t>> read_registers(std::uint8_t reg,
                                                         std::size_t count) override {
    const ssize_t put = ::write(fd_.get(), &reg, 1);
    if (put != 1) {
      return io_error("I2C register pointer write on " + device_, put < 0 ? errno : EIO);
    }
    std::vector<std::uint8_t> bytes(count, 0);
    const ssize_t got = ::read(fd_.get(), bytes.data(), count);
    if (got != static_cast<ssize_t>(count)) {
      return io_error("I2C read of " + std::to_string(count) + " bytes on " + device_,
                      got < 0 ? errno : EIO);
    }
    return bytes;
  }

 private:
  Fd fd_;
  std::string device_;
};

}  // namespace

core::Result<std::unique_ptr<SpiBus>> open_spi_bus(const SpiOptions& options) {
  if (options.speed_hz == 0 || options.speed_hz > kMaxSpiSpeedHz) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "SPI speed " + std::to_string(options.speed_hz) + " Hz is outside 1.." +
                            std::to_string(kMaxSpiSpeedHz) + " Hz"};
  }
  if (options.mode > 3) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "SPI mode " + std::to_string(options.mode) + " is not 0..3"};
  }
  const int fd = ::open(options.device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return open_error("SPI", options.device, errno);
  auto bus = std::make_unique<LinuxSpiBus>(fd, options);
  std::uint8_t mode = options.mode;
  std::uint8_t bits = 8;
  std::uint32_t speed = options.speed_hz;
  if (::ioctl(fd, SPI_IOC_WR_MODE, &mode) < 0) {
    return io_error("cannot set SPI mode on " + options.device, errno);
  }
  if (::ioctl(fd, SPI_IOC_WR_BITS_PER_WORD, &bits) < 0) {
    return io_error("cannot set 8 bits per word on " + options.device, errno);
  }
  if (::ioctl(fd, SPI_IOC_WR_MAX_SPEED_HZ, &speed) < 0) {
    return io_error("cannot set SPI speed on " + options.device, errno);
  }
  return std::unique_ptr<SpiBus>(std::move(bus));
}

core::Result<std::unique_ptr<I2cBus>> open_i2c_bus(const std::string& device, int address) {
  // 0x00..0x02 and 0x78..0x7F are reserved 7-bit addresses.
  if (address < 0x03 || address > 0x77) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "I2C address " + std::to_string(address) + " is outside 0x03..0x77"};
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return open_error("I2C", device, errno);
  auto bus = std::make_unique<LinuxI2cBus>(fd, device);
  if (::ioctl(fd, I2C_SLAVE, static_cast<unsigned long>(address)) < 0) {
    return io_error("cannot select I2C address " + std::to_string(address) + " on " + device,
                    errno);
  }
  return std::unique_ptr<I2cBus>(std::move(bus));
}

}  // namespace mwd::drivers
