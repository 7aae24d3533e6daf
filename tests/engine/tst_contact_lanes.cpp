// White box: the two-lane contact law (ContactLaw::apply_two, engine/src/contact_law.h) gives
// the same bits as the one-pair law (apply) for every case of shear_update: sliding, no slip,
// no slip with the cap shortening u, u along the normal (u . t = 0), zero history, with and
// without damping, for both lever arms.
#include <QtTest>

#include <cstring>

#include "contact_law.h"
#include "pillar/random.h"

namespace {

struct Case {
  pillar::World::Impl w;
  std::vector<pillar::Pair> pairs;
};

// n grains on a line, each touching the next (random overlaps up to 5 % of a radius), with
// random velocities; some pairs are made to rest (v = omega = 0 on both grains) and their
// histories are of every kind.
Case make_case(int n, std::uint64_t seed, double damping) {
  Case c;
  pillar::World::Impl& w = c.w;
  w.params.normal_damping_N_s_per_m = damping;
  w.g.resize(n);
  pillar::Random rng(seed);
  const double R = 0.5 * w.params.diameter_large_m;
  for (int i = 0; i < n; ++i) {
    w.g.radius[i] = R * (rng.uniform() < 0.5 ? 1.0 : 0.75);
    w.g.y[i] = 0.2 * R * (rng.uniform() - 0.5);
    w.g.x[i] = 0;
    if (i > 0) {  // at distance r_i + r_j - overlap from the grain before
      const double distance = w.g.radius[i - 1] + w.g.radius[i] - 0.05 * R * (0.1 + rng.uniform());
      const double dy = w.g.y[i] - w.g.y[i - 1];
      w.g.x[i] = w.g.x[i - 1] + std::sqrt(distance * distance - dy * dy);
    }
    const bool rests = i % 5 == 3 || i % 5 == 4;  // pairs (3,4) are at rest
    const double v = rests ? 0.0 : 1e-3;
    w.g.vx[i] = v * (rng.uniform() - 0.5);
    w.g.vy[i] = v * (rng.uniform() - 0.5);
    w.g.omega[i] = rests ? 0.0 : 0.1 * (rng.uniform() - 0.5);
  }
  const double cap = w.params.mu_grain * w.params.k_n_N_per_m * 0.05 * R / w.params.k_t_N_per_m();
  for (int i = 0; i + 1 < n; ++i) {
    pillar::Pair p{i, i + 1, 0.0, 0.0, 0.0};
    const double dx = w.g.x[i] - w.g.x[i + 1], dy = w.g.y[i] - w.g.y[i + 1];
    const double r = std::hypot(dx, dy), nx = dx / r, ny = dy / r;
    switch (i % 4) {
      case 0: break;  // a new contact: no history
      case 1: p.ut_signed = cap * (rng.uniform() - 0.5); break;    // along t, within the cap
      case 2: p.ut_signed = 10 * cap * (rng.uniform() - 0.5); break;  // beyond it: capped
      case 3:  // along the normal: u . t = 0 on the slip branch
        p.ut_x = 1e-6 * nx;
        p.ut_y = 1e-6 * ny;
        break;
    }
    if (i % 4 != 3) {
      p.ut_x = -p.ut_signed * ny;
      p.ut_y = p.ut_signed * nx;
    }
    c.pairs.push_back(p);
  }
  return c;
}

template <bool kRadiusLever, bool kDamping>
void compare_lanes(std::uint64_t seed) {
  Case c = make_case(41, seed, kDamping ? 0.5 : 0.0);
  const pillar::ContactLaw law(c.w);
  std::vector<pillar::Pair> one = c.pairs, two = c.pairs;
  std::vector<pillar::PairForce> f_one(one.size()), f_two(two.size());
  double overlap_one = 0;
  for (size_t k = 0; k < one.size(); ++k) {
    QVERIFY(law.touching(one[k]));
    law.apply<kRadiusLever, kDamping>(one[k], overlap_one, f_one[k]);
  }
  pillar::Lanes overlap_two{0.0, 0.0};
  for (size_t k = 0; k + 1 < two.size(); k += 2)
    law.apply_two<kRadiusLever, kDamping>(two[k], two[k + 1], overlap_two, f_two[k], f_two[k + 1]);
  const size_t compared = two.size() / 2 * 2;  // the lanes took the pairs two by two
  QVERIFY(compared >= 40);
  for (size_t k = 0; k < compared; ++k) {
    QVERIFY2(std::memcmp(&one[k], &two[k], sizeof(pillar::Pair)) == 0, qPrintable(QString("history of pair %1").arg(k)));
    QVERIFY2(std::memcmp(&f_one[k], &f_two[k], sizeof(pillar::PairForce)) == 0, qPrintable(QString("force of pair %1").arg(k)));
  }
  QCOMPARE(std::max(overlap_two[0], overlap_two[1]), overlap_one);
  // The cases are all there: some pairs rest, some are capped, some slide.
  int resting = 0, sliding = 0;
  for (size_t k = 0; k < one.size(); ++k) {
    const bool rests = c.w.g.vx[one[k].i] == 0 && c.w.g.vx[one[k].j] == 0;
    resting += rests;
    sliding += !rests;
  }
  QVERIFY(resting >= 5 && sliding >= 20);
}

}  // namespace

class TstContactLanes : public QObject {
  Q_OBJECT
 private slots:
  void halfLeverNoDamping() {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) compare_lanes<false, false>(seed);
  }
  void halfLeverDamping() {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) compare_lanes<false, true>(seed);
  }
  void radiusLever() {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) compare_lanes<true, false>(seed);
    for (std::uint64_t seed = 1; seed <= 20; ++seed) compare_lanes<true, true>(seed);
  }
};

QTEST_APPLESS_MAIN(TstContactLanes)
#include "tst_contact_lanes.moc"
