// When a run writes frames and samples, in whole steps, so that an interrupted and resumed run
// writes at exactly the steps an uninterrupted one does.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "pillar/params.h"

namespace pillar {

struct RunPlan {
  std::int64_t end_step = 0;         // last step of the run
  std::int64_t frame_interval = 1;   // a frame at every multiple of this (and at the end)
  std::int64_t sample_interval = 1;  // an observables sample at every multiple of this

  // Steps the bar needs to travel `strain` of H0.
  static std::int64_t steps_for_strain(const Params& p, double height0_m, double strain) {
    return std::int64_t(std::llround(strain * height0_m / (p.bar_velocity_m_per_s() * p.dt_s)));
  }
  static RunPlan make(const Params& p, double height0_m, double target_strain, double every_strain,
                      int samples_per_frame) {
    RunPlan plan;
    plan.end_step = steps_for_strain(p, height0_m, target_strain);
    plan.frame_interval = std::max<std::int64_t>(1, steps_for_strain(p, height0_m, every_strain));
    plan.sample_interval = std::max<std::int64_t>(1, plan.frame_interval / std::max(1, samples_per_frame));
    return plan;
  }
  // The first step after `step` at which something is due (or end_step).
  std::int64_t next_event(std::int64_t step) const {
    auto next_multiple = [step](std::int64_t k) { return (step / k + 1) * k; };
    return std::min({end_step, next_multiple(frame_interval), next_multiple(sample_interval)});
  }
  bool frame_due(std::int64_t step) const { return step % frame_interval == 0 || step == end_step; }
  bool sample_due(std::int64_t step) const { return step % sample_interval == 0 || step == end_step; }
};

}  // namespace pillar
