// Helpers shared by the fuzz entry functions: reading typed values from the fuzzer's bytes, and checking a
// promise of the code under test.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>

namespace trellis::fuzz {

// Aborts (a finding for libFuzzer, a crash for the regression test) when a result breaks a documented promise.
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: broken promise: %s\n", what);
  std::abort();
}

// Takes typed values from the front of the input; zeros once it runs out (so every input is usable).
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <class T>
  T take() {
    T value{};
    const std::size_t n = sizeof(T) < size_ ? sizeof(T) : size_;
    if (n > 0) std::memcpy(&value, data_, n);
    data_ += n;
    size_ -= n;
    return value;
  }
  std::span<const std::uint8_t> rest() const { return {data_, size_}; }
  bool empty() const { return size_ == 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace trellis::fuzz
