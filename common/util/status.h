// Status: the outcome of an operation that can fail, as a value (no exceptions cross module boundaries).
// A Status is ok() or carries a code and a human-readable message naming what is wrong.
// StatusOr<T> holds either a T or a non-ok Status. Both are cheap to copy when ok. Both are [[nodiscard]]: a caller
// handles the result, or says why not with `(void)`.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace lcerl {

class [[nodiscard]] Status {
 public:
  // kCancelled: stopped on request (a signal), state saved to continue. kDiverged: training went non-finite (the
  // message says what and when); the run stopped rather than go on with NaNs.
  enum class Code { kOk = 0, kInvalidArgument, kNotFound, kCorruption, kIOError, kUnavailable, kInternal,
                    kCancelled, kDiverged };

  Status() = default;
  static Status OK() { return Status(); }
  static Status InvalidArgument(std::string msg) { return Status(Code::kInvalidArgument, std::move(msg)); }
  static Status NotFound(std::string msg) { return Status(Code::kNotFound, std::move(msg)); }
  static Status Corruption(std::string msg) { return Status(Code::kCorruption, std::move(msg)); }
  static Status IOError(std::string msg) { return Status(Code::kIOError, std::move(msg)); }
  static Status Unavailable(std::string msg) { return Status(Code::kUnavailable, std::move(msg)); }
  static Status Internal(std::string msg) { return Status(Code::kInternal, std::move(msg)); }
  static Status Cancelled(std::string msg) { return Status(Code::kCancelled, std::move(msg)); }
  static Status Diverged(std::string msg) { return Status(Code::kDiverged, std::move(msg)); }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // "InvalidArgument: <message>", or "OK".
  std::string ToString() const;
  // The same code with "<context>: " before the message (OK stays OK).
  Status WithContext(const std::string& context) const {
    return ok() ? *this : Status(code_, context + ": " + message_);
  }

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT: implicit by design
  StatusOr(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace lcerl
