// Deterministic, platform-independent random numbers for the world models (sensor noise, disturbance).
//
// Counter-based: the k-th number of a stream is a pure function of (seed, stream, k), so a block can draw the
// noise of sample k without keeping a generator state, the same sample always gets the same noise (however
// often a hook is called), and streams never overlap by construction. The bits come from the SplitMix64
// sequence (Steele, Lea, Flood 2014; passes BigCrush): bits(seed, stream, k) is output k of a SplitMix64
// generator whose state starts at mix64(seed ^ mix64(stream)). Integer arithmetic only, so the bits are the
// same on every platform.
//
// uniform01 uses the top 53 bits (exact in a double). standard_normal is Box-Muller on two uniforms; it calls
// std::log, std::sqrt and std::cos. sqrt is exact in IEEE 754; log and cos are within an ulp on every
// mainstream libm, so normals agree across platforms to the last bit or two. We do not use
// std::normal_distribution, whose algorithm (and therefore whole sequence) differs between standard libraries.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace trellis::laws {

inline constexpr std::uint64_t kGoldenGamma = 0x9e3779b97f4a7c15ULL;

// The SplitMix64 output function (a bijective 64-bit mixer).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The starting state of a stream: distinct streams of one seed give unrelated sequences.
constexpr std::uint64_t stream_key(std::uint64_t seed, std::uint64_t stream) {
  return mix64(seed ^ mix64(stream + kGoldenGamma));
}

// 64 random bits, number `counter` of stream `stream` of `seed`.
constexpr std::uint64_t random_bits(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return mix64(stream_key(seed, stream) + (counter + 1) * kGoldenGamma);
}

// Uniform in [0, 1), a multiple of 2^-53.
constexpr double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return static_cast<double>(random_bits(seed, stream, counter) >> 11) * 0x1.0p-53;
}

// Standard normal N(0, 1) by Box-Muller, from the uniforms 2k and 2k + 1 of the stream.
inline double standard_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const double u1 = 1.0 - uniform01(seed, stream, 2 * counter);  // (0, 1]: log(u1) is finite
  const double u2 = uniform01(seed, stream, 2 * counter + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// A sequential SplitMix64 generator for load-time draws (e.g. the phases of a disturbance). Same bits as
// random_bits(seed, stream, 0), (.., 1), ... .
class SplitMix64 {
 public:
  constexpr SplitMix64(std::uint64_t seed, std::uint64_t stream) : state_(stream_key(seed, stream)) {}
  constexpr std::uint64_t next() {
    state_ += kGoldenGamma;
    return mix64(state_);
  }
  constexpr double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace trellis::laws
