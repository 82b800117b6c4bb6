#pragma once
// The fuzz input read as a stream of fields, and the check every harness
// asserts its properties with. Every read succeeds (zeros once the bytes run
// out), so any byte string is a valid input and a harness never branches on
// lengths that the fuzzer would then have to learn.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace tandem::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) noexcept : data_(data), size_(size) {}

  [[nodiscard]] bool empty() const noexcept { return pos_ >= size_; }
  [[nodiscard]] std::uint8_t u8() noexcept { return pos_ < size_ ? data_[pos_++] : 0; }
  [[nodiscard]] std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(le(2)); }
  [[nodiscard]] std::uint32_t u32() noexcept { return static_cast<std::uint32_t>(le(4)); }
  [[nodiscard]] std::uint64_t u64() noexcept { return le(8); }
  [[nodiscard]] std::int64_t i64() noexcept { return static_cast<std::int64_t>(le(8)); }
  /// Raw IEEE 754 bits: NaN, infinities and subnormals included on purpose.
  [[nodiscard]] double f64() noexcept {
    const std::uint64_t bits = le(8);
    double d = 0.0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// Everything not read yet.
  [[nodiscard]] std::string_view rest() noexcept {
    const std::size_t at = pos_ < size_ ? pos_ : size_;
    pos_ = size_;
    return {reinterpret_cast<const char*>(data_ + at), size_ - at};
  }

 private:
  std::uint64_t le(int bytes) noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t{u8()} << (8 * i);
    return v;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A property of the code under test does not hold: report and abort, so
/// that libFuzzer saves the input (and the replay test fails), in every
/// build type (assert() is gone under NDEBUG).
/// A magnitude inside [lo, hi], `def` for NaN: a configuration value the
/// vehicle file's range would accept (vehicle/vehicle_can.cpp), from any input.
inline double in_range(double v, double lo, double hi, double def) noexcept {
  return std::isnan(v) ? def : std::fmin(std::fmax(std::fabs(v), lo), hi);
}

[[noreturn]] inline void property_failed(const char* what, const char* file, int line) noexcept {
  std::fprintf(stderr, "%s:%d: fuzz property violated: %s\n", file, line, what);
  std::abort();
}

}  // namespace tandem::fuzz

#define FUZZ_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::tandem::fuzz::property_failed(#cond, __FILE__, __LINE__))
