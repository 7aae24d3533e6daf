// W, the boundary, the top-bar pressure, kappa and per-grain forces on hand-built frames whose
// answers are known.
#include <QtTest>

#include <cmath>

#include "pillar/measure.h"
#include "pillar/world.h"
#include "test_scenes.h"

namespace {
// A frame of large grains at the given centres; bars at `bottom` and `top`, W0 given.
pillar::WorldState frame(const std::vector<std::pair<double, double>>& c, double bottom, double top, double w0) {
  pillar::WorldState s;
  s.params.n_grains = int(c.size());
  const double R = 0.5 * s.params.diameter_large_m;
  for (auto [x, y] : c) {
    s.x_m.push_back(x);
    s.y_m.push_back(y);
    s.radius_m.push_back(R);
    s.species.push_back(pillar::Species::Large);
  }
  const size_t n = c.size();
  for (auto* v : {&s.vx_m_per_s, &s.vy_m_per_s, &s.omega_rad_per_s, &s.fx_N, &s.fy_N, &s.torque_N_m,
                  &s.ut_top_m, &s.ut_bottom_m})
    v->assign(n, 0.0);
  s.bar_bottom_y_m = bottom;
  s.bar_top_y0_m = top;
  s.width0_m = w0;
  s.height0_m = top - bottom;
  return s;
}
}  // namespace

class TstMeasureProfiles : public QObject {
  Q_OBJECT
  const double D = pillar::Params{}.diameter_large_m, R = D / 2;

 private slots:
  // W counts only grains whose top is within one D of the top bar.
  void widthNearTheTop() {
    pillar::Params p = scenes::frictionless(3);
    // Two grains at the top 4 D apart, one lower grain far out to the side.
    const std::vector<double> x{0, 4 * D, 20 * D}, y{10 * D, 10 * D, 5 * D}, r(3, R);
    pillar::World w(p, pillar::packing_from_grains(x, y, r, std::vector<pillar::Species>(3, pillar::Species::Large)));
    QVERIFY(std::abs(w.observe().width_m - 5 * D) < 1e-15);
  }

  void boundaryOfARectangle() {
    std::vector<std::pair<double, double>> c;
    for (int row = 0; row < 10; ++row)
      for (int col = 0; col < 5; ++col) c.push_back({R + col * D, R + row * D});
    const auto b = pillar::measure::boundary(frame(c, 0, 10 * D, 5 * D));
    QCOMPARE(b.y_over_W0.size(), size_t(10));
    for (size_t k = 0; k < b.y_over_W0.size(); ++k) {
      QVERIFY(std::abs(b.left_over_W0[k] + 0.5) < 1e-12);
      QVERIFY(std::abs(b.right_over_W0[k] - 0.5) < 1e-12);
      QVERIFY(std::abs(b.y_over_W0[k] - (k + 0.5) / 5.0) < 1e-12);
    }
  }

  // Two grains pressing on the top bar with overlaps 1e-6 and 3e-6 m, at the two ends of W.
  void topBarPressure() {
    const double top = 2 * D;
    auto s = frame({{R, top - R + 1e-6}, {5 * D - R, top - R + 3e-6}}, 0, top, 5 * D);
    const auto p = pillar::measure::top_bar_pressure(s, 5);  // bins of one D: one grain each end
    QVERIFY(std::abs(p.width_m - 5 * D) < 1e-12);
    const double bin = p.width_m / 5, kn2 = 2 * s.params.k_n_N_per_m;
    QVERIFY(std::abs(p.p_N_per_m.front() - kn2 * 1e-6 / bin) < 1e-9);
    QVERIFY(std::abs(p.p_N_per_m.back() - kn2 * 3e-6 / bin) < 1e-9);
    for (int k = 1; k < 4; ++k) QCOMPARE(p.p_N_per_m[k], 0.0);
    const auto f = pillar::measure::grain_forces(s);
    QVERIFY(std::abs(f.top_bar_fn_N[1] - kn2 * 3e-6) < 1e-12);
  }

  // kappa = sum m g mu v / (<F_bar> v_bar) for known displacements.
  void dissipationFraction() {
    auto a = frame({{0, 0}, {3 * D, 0}}, -R, R, 4 * D);
    auto b = a;
    b.step = 1000;
    const double dt = 1000 * a.params.dt_s;
    b.x_m[0] += 2e-6;  // v0 = 2e-6/dt, v1 = 0
    a.bar_force_N = 0.01;
    b.bar_force_N = 0.03;
    const pillar::Params& p = a.params;
    const double expected = p.mass_large_kg * p.gravity_m_per_s2 * p.mu_substrate * (2e-6 / dt) /
                            (0.02 * p.bar_velocity_m_per_s());
    QVERIFY(std::abs(pillar::measure::substrate_dissipation_fraction(a, b) - expected) < 1e-12 * expected);
  }

  void averageFlowStress() {
    std::vector<pillar::Observables> samples;
    for (int k = 0; k <= 30; ++k) {
      pillar::Observables o;
      o.strain = 0.01 * k;
      o.stress_N_per_m = o.strain <= 0.05 ? 100 * o.strain : 7.0;  // plateau 7 after yield
      samples.push_back(o);
    }
    QVERIFY(std::abs(pillar::measure::average_flow_stress_N_per_m(samples) - (5.0 + 15 * 7.0) / 16) < 1e-12);
  }

  // Two overlapping grains: F_n = k_n delta on both; the frame's total force minus the contact
  // force is the substrate friction.
  void forcesPerGrain() {
    const double delta = 2e-6;
    auto s = frame({{0, 0}, {D - delta, 0}}, -10 * D, 10 * D, 2 * D);
    const double fn = s.params.k_n_N_per_m * delta;
    s.fx_N = {0.0, 0.0};  // both stuck: friction balances the contact force exactly
    const auto f = pillar::measure::grain_forces(s);
    QCOMPARE(f.chains.size(), size_t(1));
    QVERIFY2(std::abs(f.fn_sum_N[0] - fn) < 1e-12 * fn && std::abs(f.fn_max_N[1] - fn) < 1e-12 * fn,
             qPrintable(QString("%1 %2 %3").arg(f.fn_sum_N[0]).arg(f.fn_max_N[1]).arg(fn)));
    QVERIFY(std::abs(f.substrate_N[0] - fn) < 1e-12 * fn);
  }

  // The inspector's list of one grain's contacts, against the engine itself: with no substrate
  // friction the contact forces of a grain sum to the total force the engine applied, and a
  // pair seen from either grain has the same F_n and the same F_t along that grain's tangent.
  void contactsOfOneGrainMatchTheEngine() {
    pillar::Params p;
    p.n_grains = 4;
    p.mu_substrate = 0.0;
    const double s = 0.999 * D;  // overlapping square of four grains
    pillar::World w(p, pillar::packing_from_grains({0, s, 0, s}, {0, 0, s, s}, std::vector<double>(4, R),
                                                   std::vector<pillar::Species>(4, pillar::Species::Large)));
    w.set_velocity(0, 1e-3, 0, 5.0);
    w.set_velocity(3, 0, -1e-3, -3.0);
    w.advance(10);  // a few steps: enough for shear history, too few to fly apart
    const pillar::WorldState st = w.state();
    int sliding_or_stuck_checked = 0;
    for (int i = 0; i < 4; ++i) {
      const auto c = pillar::measure::grain_contacts(st, i);
      QVERIFY(!c.contacts.empty());
      const double scale = std::hypot(c.contact_fx_N, c.contact_fy_N) + 1e-12;
      QVERIFY2(std::abs(c.contact_fx_N - st.fx_N[i]) < 1e-9 * scale && std::abs(c.contact_fy_N - st.fy_N[i]) < 1e-9 * scale,
               qPrintable(QString("grain %1: contacts (%2, %3) N, engine (%4, %5) N").arg(i)
                              .arg(c.contact_fx_N).arg(c.contact_fy_N).arg(st.fx_N[i]).arg(st.fy_N[i])));
      for (const auto& k : c.contacts) {
        if (k.partner < 0) continue;
        const auto other = pillar::measure::grain_contacts(st, k.partner);
        auto back = std::find_if(other.contacts.begin(), other.contacts.end(), [&](auto& o) { return o.partner == i; });
        QVERIFY(back != other.contacts.end());
        QVERIFY(std::abs(back->fn_N - k.fn_N) <= 1e-12 * k.fn_N);
        QVERIFY(std::abs(back->ft_N - k.ft_N) <= 1e-12 * (std::abs(k.ft_N) + 1e-30));
        QVERIFY(std::abs(k.ft_N) <= p.mu_grain * k.fn_N * (1 + 1e-9));
        ++sliding_or_stuck_checked;
      }
    }
    QVERIFY(sliding_or_stuck_checked >= 8);  // the four sides of the square, from both grains
  }
};

QTEST_APPLESS_MAIN(TstMeasureProfiles)
#include "tst_measure_profiles.moc"
