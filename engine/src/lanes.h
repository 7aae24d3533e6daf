// Two doubles in one SSE2 register (a GCC vector extension), for the step's hot loops. Each lane
// does the same IEEE operations as the scalar code it mirrors, so results keep their bits.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstring>

namespace pillar {

using Lanes = double __attribute__((vector_size(16)));
using LaneMask = std::int64_t __attribute__((vector_size(16)));  // comparisons: all ones = true

namespace lanes {
constexpr std::int64_t kSign = std::int64_t(1) << 63;
inline Lanes load(const double* p) {  // p[0], p[1], unaligned
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline Lanes square_root(Lanes v) { return Lanes{std::sqrt(v[0]), std::sqrt(v[1])}; }  // sqrtpd
inline Lanes magnitude(Lanes v) { return Lanes(LaneMask(v) & ~kSign); }  // std::abs
inline Lanes copy_sign(Lanes m, Lanes s) {                                // std::copysign
  return Lanes((LaneMask(m) & ~kSign) | (LaneMask(s) & kSign));
}
}  // namespace lanes

}  // namespace pillar
