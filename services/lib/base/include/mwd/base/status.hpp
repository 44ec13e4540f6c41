#pragma once
// Failures across component boundaries are values, not exceptions.

#include <string>
#include <utility>
#include <variant>

namespace mwd::base {

enum class StatusCode {
  kOk,
  kInvalidArgument,   // a value outside its domain (NaN, out of range, unknown name)
  kParseError,        // text that does not follow its format
  kInsufficientData,  // too few samples, or samples too poorly spread, to compute a result
  kIoError,           // a file or device could not be read or written (edge code only)
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status ok_status() { return {}; }
  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::move(value)) {}         // NOLINT(google-explicit-constructor)
  Result(Status status) : storage_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(storage_); }
  const T& value() const& { return std::get<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  // The failure; an ok Status when a value is held.
  const Status& status() const {
    static const Status kOkStatus;
    return ok() ? kOkStatus : std::get<Status>(storage_);
  }

 private:
  std::variant<T, Status> storage_;
};

}  // namespace mwd::base
