// Analytic checks of the grain-grain contact law (docs/model.md §6): elastic head-on rebound with the
// harmonic contact duration and exact momentum balance; tangential force k_t u up to mu_g F_n.
#include <QtTest>

#include <cmath>
#include <limits>

#include "pillar/world.h"
#include "test_scenes.h"

namespace {
double overlap(const pillar::World& w, int i, int j) {
  const double dx = w.x()[i] - w.x()[j], dy = w.y()[i] - w.y()[j];
  return w.radius()[i] + w.radius()[j] - std::hypot(dx, dy);
}
}  // namespace

class TstContactAnalytic : public QObject {
  Q_OBJECT
 private slots:
  // Two large grains, head-on, no substrate, no damping: restitution 1, contact duration
  // pi sqrt(m_eff / k_n), total momentum conserved to round-off.
  void headOnRebound() {
    pillar::Params p = scenes::frictionless(2);
    p.dt_s = 1e-7;
    const double D = p.diameter_large_m, v0 = 0.02;
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}, {D + 1e-6, 0.0}});
    w.set_velocity(0, v0, 0, 0);
    const double m = p.mass_large_kg, p0 = m * v0;
    long first = -1, last = -1;
    for (long s = 1; s <= 40000; ++s) {
      w.step();
      if (overlap(w, 0, 1) > 0) {
        if (first < 0) first = s;
        last = s;
      }
      const double momentum = m * (w.vx()[0] + w.vx()[1]);
      QVERIFY2(std::abs(momentum - p0) <= 1e-12 * p0, "momentum not conserved");
      QVERIFY(std::abs(m * (w.vy()[0] + w.vy()[1])) <= 1e-20);
    }
    QVERIFY(first > 0 && last > first && last < 40000);
    const double duration = double(last - first + 1) * p.dt_s;
    const double expected = M_PI * std::sqrt(0.5 * m / p.k_n_N_per_m);
    QVERIFY2(std::abs(duration - expected) <= 2 * p.dt_s,
             qPrintable(QString("duration %1 s, expected %2 s").arg(duration).arg(expected)));
    // After the collision the grains have swapped velocities: restitution 1.
    const double restitution = (w.vx()[1] - w.vx()[0]) / v0;
    QVERIFY2(std::abs(restitution - 1.0) < 1e-4, qPrintable(QString::number(restitution, 'g', 10)));
    QVERIFY(std::abs(w.vx()[0]) < 1e-4 * v0);
  }

  // Two heavy grains pressed together with a fixed normal load; one slides tangentially.
  // F_t must equal k_t times the tangential displacement of the contact points until it reaches
  // mu_g F_n, and then stay there.
  void tangentialSpringAndCoulombCap() {
    pillar::Params p = scenes::frictionless(2);
    p.mass_large_kg = 1.0;  // heavy, so the load barely changes the kinematics
    p.mu_grain = 0.2;
    const double D = p.diameter_large_m, delta = 1e-5, fn = p.k_n_N_per_m * delta;
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}, {D - delta, 0.0}});
    w.set_external_force(0, fn, 0, 0);  // balances the normal repulsion
    w.set_external_force(1, -fn, 0, 0);
    const double vt = 1e-2;  // reaches the cap in ~70 steps, long before the load changes v
    w.set_velocity(1, 0, vt, 0);
    const double kt = p.k_t_N_per_m(), cap = p.mu_grain * fn;
    double u = 0;  // integrated tangential displacement of the contact points (m)
    bool saturated = false;
    for (int s = 0; s < 3000; ++s) {
      // Contact-point slip velocity with the lever arm r/2, from the velocities of this step.
      const double dx = w.x()[0] - w.x()[1], dy = w.y()[0] - w.y()[1], r = std::hypot(dx, dy);
      const double n0x = dx / r, n0y = dy / r;
      const double spin = 0.5 * r * (w.omega()[0] + w.omega()[1]);
      const double vrx = w.vx()[0] - w.vx()[1] + spin * n0y, vry = w.vy()[0] - w.vy()[1] - spin * n0x;
      const double vt_rel = -n0y * vrx + n0x * vry;  // along t = z x n
      w.step();
      u += vt_rel * p.dt_s;
      // Project the contact force on the normal of the new positions, where it was computed.
      const double dx1 = w.x()[0] - w.x()[1], dy1 = w.y()[0] - w.y()[1], r1 = std::hypot(dx1, dy1);
      const double nx = dx1 / r1, ny = dy1 / r1;
      const double fx = w.fx()[0] - fn, fy = w.fy()[0];  // contact force on grain 0
      const double ft = -ny * fx + nx * fy;
      const double fnormal = fx * nx + fy * ny;
      if (std::abs(kt * u) < 0.98 * cap) {
        QVERIFY2(std::abs(ft + kt * u) <= 2e-3 * std::abs(kt * u) + 1e-12,
                 qPrintable(QString("step %1: F_t %2, -k_t u %3").arg(s).arg(ft).arg(-kt * u)));
      } else if (std::abs(kt * u) > 1.02 * cap) {
        saturated = true;
        QVERIFY2(std::abs(std::abs(ft) - p.mu_grain * fnormal) <= 1e-9 * cap,
                 qPrintable(QString("|F_t| %1, mu_g F_n %2").arg(std::abs(ft)).arg(p.mu_grain * fnormal)));
      }
    }
    QVERIFY2(saturated, "the test never reached Coulomb sliding");
  }

  // docs/model.md §3: u_t is rotated into the current tangent line with its length restored. A
  // history set at 60 degrees to the tangent (a contact whose normal turned under it) must give
  // |F_t| = k_t |u|, not the k_t |u| cos 60 of a bare projection, with the sign of u . t; for
  // both lever arms. The grains move at 1e-9 m/s, so the slip adds ~1e-14 m to |u| = 2e-6 m.
  void shearHistoryKeepsItsLengthWhenRotated() {
    for (const pillar::LeverArm lever : {pillar::LeverArm::HalfDistance, pillar::LeverArm::Radius}) {
      for (const double side : {1.0, -1.0}) {
        pillar::Params p = scenes::frictionless(2);
        p.mu_grain = 0.5;
        p.lever_arm = lever;
        const double D = p.diameter_large_m, delta = 1e-5, length = 2e-6;
        pillar::WorldState s = scenes::free_grains(p, {{0.0, 0.0}, {D - delta, 0.0}}).state();
        // n = (x0 - x1)/r = (-1, 0), t = z x n = (0, -1).
        const double nx = -1, ny = 0, tx = 0, ty = -1, c = 0.5, sn = std::sqrt(0.75);
        const double ux = side * length * c * tx + length * sn * nx, uy = side * length * c * ty + length * sn * ny;
        s.contacts = {{0, 1, ux, uy, std::numeric_limits<double>::quiet_NaN()}};
        s.vy_m_per_s[1] = 1e-9;  // moving: the sliding path, which rotates u
        pillar::World w(s);
        w.remove_bars();  // a state does not keep their removal
        w.step();
        const pillar::WorldState after = w.state();
        const double ft = after.fx_N[0] * tx + after.fy_N[0] * ty;  // F_t on grain 0 along t
        const double expected = -side * p.k_t_N_per_m() * length;
        QVERIFY2(std::abs(ft - expected) <= 1e-6 * std::abs(expected),
                 qPrintable(QString("lever %1, side %2: F_t %3, expected %4")
                                .arg(int(lever)).arg(side).arg(ft).arg(expected)));
        QVERIFY(w.contact_count() == 1);
      }
    }
  }

  // A contact of two grains at rest in translation, one of them spinning, slips: the spin alone
  // loads the tangential spring, |F_t| = k_t (r/2) |omega| dt after one step. (The pair loop
  // tells resting contacts by a per-grain flag; a flag that forgot omega would give F_t = 0.)
  void spinAloneLoadsTheTangentialSpring() {
    pillar::Params p = scenes::frictionless(2);
    p.mu_grain = 0.5;
    const double D = p.diameter_large_m, delta = 1e-5, omega = 2.0;
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}, {D - delta, 0.0}});
    w.set_velocity(0, 0, 0, omega);
    w.step();
    const pillar::WorldState s = w.state();
    const double r = D - delta;  // the grains barely move in one step
    const double ft = s.fy_N[0];  // the normal is along x: tangential is y
    const double expected = p.k_t_N_per_m() * 0.5 * r * omega * p.dt_s;
    QVERIFY2(std::abs(std::abs(ft) - expected) <= 1e-6 * expected,
             qPrintable(QString("|F_t| %1, expected %2").arg(std::abs(ft)).arg(expected)));
    QVERIFY(std::abs(s.fy_N[0] + s.fy_N[1]) <= 1e-12 * expected);
  }

  // The radius lever arm (LAMMPS's) conserves angular momentum about the contact as well:
  // equal and opposite tangential forces, torques R_i F_t and R_j F_t.
  void radiusLeverArmTorques() {
    pillar::Params p = scenes::frictionless(2);
    p.mu_grain = 0.5;
    p.lever_arm = pillar::LeverArm::Radius;
    const double D = p.diameter_large_m, d = p.diameter_small_m;
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}, {0.5 * (D + d) - 1e-5, 0.0}}, {false, true});
    w.set_velocity(0, 0, 1e-3, 0);
    w.step();
    w.step();
    const pillar::WorldState s = w.state();
    const double ft0 = s.fy_N[0];  // contact normal is along x: tangential is y
    QVERIFY(std::abs(ft0) > 0);
    QVERIFY(std::abs(s.fy_N[0] + s.fy_N[1]) <= 1e-18);
    // n points from grain 1 to grain 0 (-x); torque on 0 = (-R0 n) x F_t = R0 * ft0 * (nx=-1 => +)
    QVERIFY(std::abs(s.torque_N_m[0] / s.torque_N_m[1] - s.radius_m[0] / s.radius_m[1]) < 1e-12);
  }
};

QTEST_APPLESS_MAIN(TstContactAnalytic)
#include "tst_contact_analytic.moc"
