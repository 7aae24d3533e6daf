// A reproducible random stream: std::mt19937_64 is specified bit for bit by the standard, but
// the std:: distributions are not, so uniforms are made here from the raw 64-bit output.
#pragma once
#include <cstdint>
#include <random>

namespace pillar {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pillar
