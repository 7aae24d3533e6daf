// The packing checks of docs/model.md §2.7, shared by the fast (N = 1000) and slow (N = 4000) tests.
#pragma once
#include <QtTest>

#include <cmath>

#include "pillar/packing.h"

inline void check_packing(const pillar::Packing& pk, double d_large_m) {
  const int n = pk.n;
  QCOMPARE(int(pk.x_m.size()), n);
  int large = 0;
  for (auto s : pk.species) large += s == pillar::Species::Large;
  QCOMPARE(large, (n + 1) / 2);
  // No overlap beyond 1e-6 D (all pairs, with a cell-free O(N^2) loop: independent of the engine).
  double worst = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double dx = pk.x_m[i] - pk.x_m[j], dy = pk.y_m[i] - pk.y_m[j];
      const double reach = pk.radius_m[i] + pk.radius_m[j];
      if (std::abs(dx) > reach || std::abs(dy) > reach) continue;
      worst = std::max(worst, reach - std::hypot(dx, dy));
    }
  QVERIFY2(worst <= 1e-6 * d_large_m, qPrintable(QString("overlap %1 D").arg(worst / d_large_m)));
  // Area fraction near the bidisperse jamming point (about 0.84).
  QVERIFY2(pk.area_fraction > 0.82 && pk.area_fraction < 0.86, qPrintable(QString::number(pk.area_fraction)));
  // Pressure end condition, at the 1e-5 box resolution.
  QVERIFY(pk.pressure_eps_per_D2 < 1e-10);
  QVERIFY(pk.box_expansion_resolution <= 1e-5 * (1 + 1e-6));
  // Pillar geometry: 2:1 box, bars tangent to the lowest and highest grain.
  QVERIFY(std::abs(pk.height0_m / pk.width0_m - 2.0) < 0.1);
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    lo = std::min(lo, pk.y_m[i] - pk.radius_m[i]);
    hi = std::max(hi, pk.y_m[i] + pk.radius_m[i]);
    QVERIFY(pk.x_m[i] >= 0 && pk.x_m[i] <= pk.width0_m);
  }
  QCOMPARE(pk.bar_bottom_y_m, lo);
  QCOMPARE(pk.bar_top_y_m, hi);
}
