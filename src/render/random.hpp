// Deterministic random numbers for the renderer. Hand-written rather than <random> distributions, whose
// output differs between standard libraries: a scene or a noise pattern depends only on the seed.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace kazeslam::render::detail {

// SplitMix64's finaliser: a bijective mix of all 64 input bits, used both as a stream and as a hash.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hash_combine(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }

// Uniform in (0, 1): the top 53 bits, offset by half a step so that log() of it is finite.
inline double unit_interval(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

// One standard normal value from a 64-bit key (Box-Muller on two hashes of the key): a pure function of
// the key, so noise does not depend on which thread draws it or in which order.
inline double gaussian_from_key(std::uint64_t key) {
  const double u1 = unit_interval(mix64(key));
  const double u2 = unit_interval(mix64(key ^ 0x5851f42d4c957f2dULL));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// A sequential stream for building scenes and paths.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix64(state_++); }
  double uniform(double low, double high) { return low + (high - low) * unit_interval(next()); }
  int index(int count) { return static_cast<int>(next() % static_cast<std::uint64_t>(count)); }
  bool coin() { return (next() & 1U) != 0; }

 private:
  std::uint64_t state_;
};

}  // namespace kazeslam::render::detail
