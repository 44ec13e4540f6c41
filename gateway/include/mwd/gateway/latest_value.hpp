#pragma once
// A one-slot mailbox: holds only the newest value put, never a queue. The gateway's attitude
// callback puts, its line writer takes; a value replaced before it was taken is counted, not
// sent. Not synchronised: the owner guards it with its own mutex (the one its condition
// variable waits on).

#include <cstdint>
#include <optional>
#include <utility>

namespace mwd::gateway {

template <typename T>
class LatestValue {
 public:
  // Stores value; returns true when it replaced one that was never taken.
  bool put(T value) {
    const bool replaced = value_.has_value();
    value_ = std::move(value);
    if (replaced) ++superseded_;
    return replaced;
  }
  // The newest value, once: the slot is empty afterwards.
  std::optional<T> take() {
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }
  bool has_value() const { return value_.has_value(); }
  // Values replaced before they were taken, since construction.
  std::uint64_t superseded() const { return superseded_; }

 private:
  std::optional<T> value_;
  std::uint64_t superseded_ = 0;
};

}  // namespace mwd::gateway
