// The pair loop's very long lists in AVX2 lanes (contact_forces.cpp, ListForm kVeryLongList):
// the touching test and the contact law (contact_law.h) of four pairs at a time, with no branch
// on any pair's outcome, which the branch predictor cannot hold for a list that long. Only
// contact_forces.cpp includes it.
#pragma once
#if defined(__x86_64__)
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "contact_law.h"

namespace pillar::contact_law {

// The contact law of the touching pairs touching[0, n), four at a time in AVX2 lanes: the same
// IEEE operations as ContactLaw::in_contact with the sign by a select (no fused multiply-add,
// std::min and std::max by their operand order, both branches computed and blended), so the
// same bits. Results go to `out` (law_in_lanes, below), slot by slot; the caller writes the
// history and scatters the forces in list order.
struct LaneResults {
  static constexpr int kCap = 128;
  alignas(32) double fx[kCap], fy[kCap], torque_i[kCap], torque_j[kCap], ut_x[kCap], ut_y[kCap], ut_signed[kCap];
};

// a[i0], ..., a[i3] in lanes 0 to 3.
__attribute__((target("avx2"))) inline __m256d four_of(const double* a, int i0, int i1, int i2, int i3) {
  return _mm256_set_pd(a[i3], a[i2], a[i1], a[i0]);
}

// For each mask of four "apart" bits, the lanes whose bit is clear, in order (then any).
struct LanesOfMask {
  alignas(16) std::int32_t clear[16][4];
  constexpr LanesOfMask() : clear{} {
    for (int m = 0; m < 16; ++m) {
      int n = 0;
      for (int l = 0; l < 4; ++l)
        if (!((m >> l) & 1)) clear[m][n++] = l;
      while (n < 4) clear[m][n++] = 0;
    }
  }
};
inline constexpr LanesOfMask kLanesOfMask{};

// The pairs [k0, k1) sorted into touching and apart (ContactLaw::Geometry::apart, the same
// comparison lane by lane), four at a time: each list gets its four indices in one store and
// its count advanced by the lanes that belong to it. Both lists need room for 3 entries more
// than they get.
__attribute__((target("avx2"))) inline void sort_touching_in_lanes(const ContactLaw& law, const Pair* pairs, int k0, int k1,
                                                                   int* touching, int& touching_n, int* apart,
                                                                   int& apart_n) {
  int near_n = touching_n, far_n = apart_n;  // locals: the stores through the lists might alias the references
  int k = k0;
  for (; k + 4 <= k1; k += 4) {
    const Pair* p = pairs + k;
    const int i0 = p[0].i, i1 = p[1].i, i2 = p[2].i, i3 = p[3].i;
    const int j0 = p[0].j, j1 = p[1].j, j2 = p[2].j, j3 = p[3].j;
    const __m256d dx = _mm256_sub_pd(four_of(law.x, i0, i1, i2, i3), four_of(law.x, j0, j1, j2, j3));
    const __m256d dy = _mm256_sub_pd(four_of(law.y, i0, i1, i2, i3), four_of(law.y, j0, j1, j2, j3));
    const __m256d rsum = _mm256_add_pd(four_of(law.rad, i0, i1, i2, i3), four_of(law.rad, j0, j1, j2, j3));
    const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    // r2 >= rsum^2, false for a NaN (which counts as touching), as Geometry::apart
    const int far = _mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(rsum, rsum), _CMP_GE_OQ));
    const __m128i base = _mm_set1_epi32(k);
    const __m128i near_lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kLanesOfMask.clear[far]));
    const __m128i far_lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kLanesOfMask.clear[far ^ 15]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(touching + near_n), _mm_add_epi32(base, near_lanes));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(apart + far_n), _mm_add_epi32(base, far_lanes));
    const int lanes_far = _mm_popcnt_u32(unsigned(far));
    near_n += 4 - lanes_far;
    far_n += lanes_far;
  }
  touching_n = near_n;
  apart_n = far_n;
  law.sort_touching<false>(pairs, k, k1, nullptr, touching, touching_n, apart, apart_n);  // the last few
}

template <bool kRadiusLever, bool kDamping>
__attribute__((target("avx2"))) inline void law_in_lanes(const ContactLaw& law, const Pair* pairs, const int* touching,
                                                         int n, LaneResults& out, double& largest) {
  const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d half = _mm256_set1_pd(0.5), kn = _mm256_set1_pd(law.kn), neg_kt = _mm256_set1_pd(-law.kt);
  const __m256d mu_over_kt = _mm256_set1_pd(law.mu_over_kt), dt = _mm256_set1_pd(law.dt);
  const __m256d gamma = _mm256_set1_pd(law.gamma);
  __m256d largest_in_lanes = _mm256_set1_pd(largest);
  for (int t = 0; t < n; t += 4) {
    const Pair* p[4];
    for (int l = 0; l < 4; ++l) p[l] = &pairs[touching[std::min(t + l, n - 1)]];  // the tail repeats the last
    const int i0 = p[0]->i, i1 = p[1]->i, i2 = p[2]->i, i3 = p[3]->i;
    const int j0 = p[0]->j, j1 = p[1]->j, j2 = p[2]->j, j3 = p[3]->j;
    const __m256d dx = _mm256_sub_pd(four_of(law.x, i0, i1, i2, i3), four_of(law.x, j0, j1, j2, j3));
    const __m256d dy = _mm256_sub_pd(four_of(law.y, i0, i1, i2, i3), four_of(law.y, j0, j1, j2, j3));
    const __m256d rad_i = four_of(law.rad, i0, i1, i2, i3), rad_j = four_of(law.rad, j0, j1, j2, j3);
    const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d r = _mm256_sqrt_pd(r2), inv_r = _mm256_div_pd(one, r);
    const __m256d nx = _mm256_mul_pd(dx, inv_r), ny = _mm256_mul_pd(dy, inv_r);
    const __m256d delta = _mm256_sub_pd(_mm256_add_pd(rad_i, rad_j), r);
    largest_in_lanes = _mm256_max_pd(delta, largest_in_lanes);  // std::max(largest_in_lanes, delta)
    const __m256d li = kRadiusLever ? rad_i : _mm256_mul_pd(half, r);
    const __m256d lj = kRadiusLever ? rad_j : _mm256_mul_pd(half, r);
    const __m256d fn_rest = _mm256_mul_pd(kn, delta);
    const __m256d ux0 = _mm256_set_pd(p[3]->ut_x, p[2]->ut_x, p[1]->ut_x, p[0]->ut_x);
    const __m256d uy0 = _mm256_set_pd(p[3]->ut_y, p[2]->ut_y, p[1]->ut_y, p[0]->ut_y);
    const __m256d us0 = _mm256_set_pd(p[3]->ut_signed, p[2]->ut_signed, p[1]->ut_signed, p[0]->ut_signed);
    const unsigned char* ar = law.at_rest;
    const __m256d rest = _mm256_castsi256_pd(_mm256_set_epi64x(
        -std::int64_t((ar[i3] & ar[j3]) != 0), -std::int64_t((ar[i2] & ar[j2]) != 0),
        -std::int64_t((ar[i1] & ar[j1]) != 0), -std::int64_t((ar[i0] & ar[j0]) != 0)));
    // At rest (shear_at_rest): |u| capped, and u rewritten only if the cap moved it.
    const __m256d abs_us = _mm256_andnot_pd(sign, us0);
    const __m256d capped = _mm256_min_pd(_mm256_mul_pd(mu_over_kt, fn_rest), abs_us);  // std::min(|us|, cap)
    const __m256d moved = _mm256_cmp_pd(capped, abs_us, _CMP_NEQ_UQ);
    const __m256d us_capped = _mm256_or_pd(capped, _mm256_and_pd(sign, us0));
    const __m256d us_rest = _mm256_blendv_pd(us0, us_capped, moved);
    const __m256d ux_rest = _mm256_blendv_pd(ux0, _mm256_mul_pd(_mm256_xor_pd(us_capped, sign), ny), moved);
    const __m256d uy_rest = _mm256_blendv_pd(uy0, _mm256_mul_pd(us_capped, nx), moved);
    // Moving (shear_update with the sign by a select).
    const __m256d dvx = _mm256_sub_pd(four_of(law.vx, i0, i1, i2, i3), four_of(law.vx, j0, j1, j2, j3));
    const __m256d dvy = _mm256_sub_pd(four_of(law.vy, i0, i1, i2, i3), four_of(law.vy, j0, j1, j2, j3));
    __m256d fn_move = fn_rest;
    if constexpr (kDamping) {
      const __m256d dv_d = _mm256_add_pd(_mm256_mul_pd(dvx, dx), _mm256_mul_pd(dvy, dy));
      fn_move = _mm256_max_pd(_mm256_sub_pd(fn_rest, _mm256_mul_pd(_mm256_mul_pd(gamma, dv_d), inv_r)), zero);
    }
    const __m256d om_i = four_of(law.om, i0, i1, i2, i3), om_j = four_of(law.om, j0, j1, j2, j3);
    const __m256d spin_r = kRadiusLever
                               ? _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(li, om_i), _mm256_mul_pd(lj, om_j)), r)
                               : _mm256_mul_pd(_mm256_mul_pd(half, _mm256_add_pd(om_i, om_j)), r2);
    const __m256d v_rel_td = _mm256_sub_pd(_mm256_sub_pd(_mm256_mul_pd(dvy, dx), _mm256_mul_pd(dvx, dy)), spin_r);
    const __m256d a = _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(dx, uy0), _mm256_mul_pd(dy, ux0)), _mm256_mul_pd(dt, v_rel_td));
    const __m256d b = _mm256_add_pd(_mm256_mul_pd(dx, ux0), _mm256_mul_pd(dy, uy0));
    const __m256d root = _mm256_mul_pd(_mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b))), inv_r);
    const __m256d length = _mm256_min_pd(_mm256_mul_pd(mu_over_kt, fn_move), root);  // std::min(root, cap)
    const __m256d signed_u = _mm256_and_pd(_mm256_cmp_pd(a, zero, _CMP_NEQ_UQ),
                                           _mm256_or_pd(_mm256_andnot_pd(sign, length), _mm256_and_pd(sign, a)));
    const __m256d us = _mm256_blendv_pd(signed_u, us_rest, rest);
    const __m256d ux = _mm256_blendv_pd(_mm256_mul_pd(_mm256_xor_pd(signed_u, sign), ny), ux_rest, rest);
    const __m256d uy = _mm256_blendv_pd(_mm256_mul_pd(signed_u, nx), uy_rest, rest);
    const __m256d fn = _mm256_blendv_pd(fn_move, fn_rest, rest);
    const __m256d ft = _mm256_mul_pd(neg_kt, us);
    _mm256_store_pd(out.fx + t, _mm256_sub_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(ft, ny)));
    _mm256_store_pd(out.fy + t, _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(ft, nx)));
    _mm256_store_pd(out.torque_i + t, _mm256_mul_pd(li, ft));
    _mm256_store_pd(out.torque_j + t, _mm256_mul_pd(lj, ft));
    _mm256_store_pd(out.ut_x + t, ux);
    _mm256_store_pd(out.ut_y + t, uy);
    _mm256_store_pd(out.ut_signed + t, us);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, largest_in_lanes);
  for (double d : lanes) largest = std::max(largest, d);
}

}  // namespace pillar::contact_law
#endif
