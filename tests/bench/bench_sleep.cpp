// bench_sleep: the saving and the exactness of sleeping grains (docs/model.md §5) in plastic flow.
// For each N: compress the pillar past yield (strain 0.02, bar speed-up 1000), then run the same
// steps at the study's dt and v_c (or --speedup S) twice from that state, without and with
// sleeping, and compare.
// Prints CSV:
//   n,steps,threads,wall_plain_s,wall_sleep_s,speedup,mean_asleep_fraction,max_dx_D,max_dv_over_vc
// max_dx_D is the largest difference of any grain's position between the two runs, in D, after
// the last step (sleeping is exact: it should be 0); on stderr the same every tenth of the run.
// Usage: bench_sleep [--n 1000,4000] [--steps 100000] [--speedup 1] [--pre-strain 0.02] [--threads 1]
//                    [--packings DIR] [--state run.h5]
// --state starts both runs from the last frame of a trajectory (its own N and parameters), e.g.
// a run at the study's dt and v_c: the state of the real protocol rather than a fast-compressed one.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bench_common.h"
#include "pillar/run_plan.h"
#include "pillar/world.h"

namespace {

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--n", "--steps", "--speedup", "--pre-strain", "--threads", "--packings", "--state"});
  std::vector<int> sizes{1000, 4000};
  long steps = 100000;
  int threads = 1;
  double speedup = 1;  // bar speed-up of the compared runs
  double pre_strain = 0.02;  // reached first with a bar speed-up of 1000
  std::string state_file;    // --state run.h5: start from its last frame instead
  std::string dir = "bench-packings";
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--n")) sizes = bench::int_list(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) steps = std::atol(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--threads")) threads = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--packings")) dir = argv[k + 1];
    else if (!std::strcmp(argv[k], "--speedup")) speedup = std::atof(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--pre-strain")) pre_strain = std::atof(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--state")) state_file = argv[k + 1];
  }
  std::printf("n,steps,threads,wall_plain_s,wall_sleep_s,speedup,mean_asleep_fraction,max_dx_D,max_dv_over_vc\n");
  if (!state_file.empty()) {
    pillar::TrajectoryReader in(state_file);
    sizes = {int(in.params().n_grains)};
  }
  for (int n : sizes) {
    pillar::WorldState s;
    if (!state_file.empty()) {  // a real run's state, with its own parameters
      pillar::TrajectoryReader in(state_file);
      s = in.state(in.frame_count() - 1);
    } else {
      const pillar::Packing packing = bench::cached_packing(n, 1, dir);
      pillar::Params pre_params;
      pre_params.n_grains = n;
      pre_params.bar_speedup = 1000;
      pillar::World pre(pre_params, packing);
      pre.advance(pillar::RunPlan::steps_for_strain(pre_params, pre.height0_m(), pre_strain));
      s = pre.state();
      s.params.bar_speedup = speedup;
      s.bar_top_y0_m = pre.bar_top_y_m() + s.params.bar_velocity_m_per_s() * s.params.dt_s * double(s.step);
    }
    const pillar::Params p = s.params;
    pillar::World plain(s), sleepy(s);
    plain.set_sleeping(false);
    plain.set_adaptive_step(false);  // a fixed setting on both sides (the sleepy one steps by step())
    plain.set_threads(threads);
    sleepy.set_threads(threads);
    const long chunk = std::max(1L, steps / 10);
    double wall_plain = 0, wall_sleep = 0, asleep_sum = 0;
    long asleep_samples = 0, steps_all_awake = 0;
    for (long done = 0; done < steps; done += chunk) {
      const long todo = std::min(chunk, steps - done);
      auto t0 = std::chrono::steady_clock::now();
      plain.advance(todo);
      wall_plain += bench::seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < todo; ++k) {  // one step at a time, to average the asleep fraction
        sleepy.step();
        asleep_sum += sleepy.asleep_count();
        steps_all_awake += sleepy.asleep_count() == 0;
        ++asleep_samples;
        if (sleepy.step_count() % sleepy.watchdog_interval == 0) sleepy.check_health();
      }
      wall_sleep += bench::seconds_since(t0);
      std::fprintf(stderr, "N = %d, step %ld: strain %.5f, asleep %.3f, max |dx| %.3g D\n", n, done + todo,
                   sleepy.strain(), double(sleepy.asleep_count()) / n,
                   max_difference(plain.x(), sleepy.x()) / p.diameter_large_m);
    }
    std::fprintf(stderr, "N = %d: %.1f %% of the steps had no grain asleep\n", n, 100.0 * double(steps_all_awake) / double(steps));
    for (const pillar::World* w : {&plain, &sleepy}) {
      const pillar::StepProfile& pr = w->profile();
      const double per = 1e9 / (double(steps) * n);
      std::fprintf(stderr, "N = %d, %s, stages (ns/grain-step): contacts %.2f, kick+drift %.2f, substrate+kick %.2f, neighbours %.2f\n",
                   n, w->sleeping() ? "sleeping" : "plain", pr.contacts_s * per, pr.integrate_s * per, pr.substrate_s * per,
                   pr.neighbour_s * per);
    }
    const double dx = std::max(max_difference(plain.x(), sleepy.x()), max_difference(plain.y(), sleepy.y()));
    const double dv = std::max(max_difference(plain.vx(), sleepy.vx()), max_difference(plain.vy(), sleepy.vy()));
    std::printf("%d,%ld,%d,%.2f,%.2f,%.2f,%.3f,%.3g,%.3g\n", n, steps, plain.threads(), wall_plain, wall_sleep,
                wall_plain / wall_sleep, asleep_sum / (double(asleep_samples) * n), dx / p.diameter_large_m,
                dv / p.bar_velocity_m_per_s());
    std::fflush(stdout);
  }
  return 0;
}
