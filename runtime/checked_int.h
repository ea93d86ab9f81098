#pragma once
// Integer arithmetic that says when it overflows instead of wrapping (signed overflow is undefined behaviour):
// element indices, slice starts and port widths come from user files, so any sum or product of them is checked.

#include <optional>

namespace trellis {

template <class Int>
std::optional<Int> checked_add(Int a, Int b) {
  Int r;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

template <class Int>
std::optional<Int> checked_sub(Int a, Int b) {
  Int r;
  if (__builtin_sub_overflow(a, b, &r)) return std::nullopt;
  return r;
}

template <class Int>
std::optional<Int> checked_mul(Int a, Int b) {
  Int r;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

}  // namespace trellis
