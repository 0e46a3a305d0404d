#pragma once
// The bytes of a fuzzer's input read as the values an entry point takes. Most values land
// in the range a caller means; a value's first byte can instead pick an awkward one (NaN,
// the infinities, signed zero, a denormal, huge magnitudes, the bytes' raw double) that a
// robot's driver, a bad calibration or a corrupted message could hand over. Once the bytes
// run out every read gives the range's low end, so any input is a complete case.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace memnav::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool exhausted() const { return pos_ >= size_; }

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }

  bool flag() { return byte() & 1u; }

  /// An integer in [lo, hi].
  int integer(int lo, int hi) {
    const unsigned span = static_cast<unsigned>(hi - lo) + 1u;
    const unsigned raw = static_cast<unsigned>(byte()) << 8 | byte();
    return lo + static_cast<int>(raw % span);
  }

  /// A value in [lo, hi], in 65536 steps.
  double within(double lo, double hi) {
    const unsigned raw = static_cast<unsigned>(byte()) << 8 | byte();
    return lo + (hi - lo) * raw / 65535.0;
  }

  /// Mostly a value in [lo, hi]; one first byte in 16 picks an awkward value instead.
  double value(double lo, double hi) {
    const std::uint8_t pick = byte();
    if (pick < 240) return within(lo, hi);
    switch (pick - 240) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return -0.0;
      case 4: return std::numeric_limits<double>::denorm_min();
      case 5: return 1e300;
      case 6: return -1e300;
      case 7: return 1e9;
      case 8: return -1e9;
      case 9: return std::numeric_limits<double>::max();
      case 10: return hi * 1.5 - lo * 0.5;  // a little past the range
      default: return raw_double();
    }
  }

 private:
  double raw_double() {
    std::uint8_t bytes[sizeof(double)] = {};
    for (std::uint8_t& b : bytes) b = byte();
    double out;
    std::memcpy(&out, bytes, sizeof out);
    return out;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Stops the process, for libFuzzer to report the input: an invariant did not hold.
[[noreturn]] void violated(const char* what);

}  // namespace memnav::fuzz
