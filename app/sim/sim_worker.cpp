#include "sim_worker.h"

#include <chrono>
#include <cmath>

#include "pillar/errors.h"
#include "pillar/measure.h"
#include "pillar/units.h"

namespace sim {

namespace {
using Clock = std::chrono::steady_clock;
constexpr double kIntervalTau = 2.0 / 15;  // R/v_c: the study's default for v, J2, D2min
constexpr int kRingSlots = 9;              // interval / 8 apart: the newest and 8 older
}  // namespace

SimWorker::SimWorker(QObject* parent) : QThread(parent) {
  qRegisterMetaType<QVector<sim::Sample>>("QVector<sim::Sample>");
}

SimWorker::~SimWorker() {
  request_stop();
  wait();
}

pillar::Params SimWorker::params() const {
  std::lock_guard<std::mutex> lock(params_mutex_);
  return params_;
}

void SimWorker::start_run(const pillar::Params& p) {
  pillar::validate(p);  // throws ParamError with the reason
  const bool repack = !world_ || p.n_grains != packing_.n || p.seed != packing_.seed ||
                      p.diameter_small_m / p.diameter_large_m != params_.diameter_small_m / params_.diameter_large_m;
  if (repack) {
    pillar::PackingOptions opt;
    opt.n = p.n_grains;
    opt.seed = p.seed;
    opt.small_over_large = p.diameter_small_m / p.diameter_large_m;
    emit packing_progress(0.0, "generating the packing");
    packing_ = pillar::generate_packing(opt, p.diameter_large_m, [this](double f, const std::string& s) {
      emit packing_progress(f, QString::fromStdString(s));
      if (stop_) throw pillar::ParamError("cancelled");
    });
    emit packing_progress(1.0, "packing ready");
  }
  world_ = std::make_unique<pillar::World>(p, packing_);
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    params_ = p;
  }
  interval_steps_ = std::max<std::int64_t>(8, std::llround(pillar::measure::interval_s(p, kIntervalTau) / p.dt_s));
  ring_x_.clear();
  ring_y_.clear();
  ring_step_.clear();
  ring_bar_force_.clear();
  pending_.clear();
  remember_positions();
  emit run_reset(world_->width0_m() / p.diameter_large_m, world_->height0_m() / p.diameter_large_m);
  for (const std::string& w : pillar::warnings(p)) emit message(QString::fromStdString("warning: " + w));
}

void SimWorker::apply(Command& c) {
  try {
    if (auto* s = std::get_if<SetParams>(&c)) start_run(s->params);
    else if (std::holds_alternative<Reset>(c)) start_run(params());
    else if (auto* st = std::get_if<StepOnce>(&c)) {
      if (world_) world_->advance(st->steps);
    } else if (auto* f = std::get_if<SetField>(&c)) {
      field_ = f->field;
      chains_ = f->chains;
    } else if (auto* in = std::get_if<SetInspector>(&c)) {
      inspector_ = in->wanted;
    }
  } catch (const pillar::BlowUpError& e) {
    playing_ = false;
    emit message(QString("stopped: ") + e.what());
  } catch (const std::exception& e) {
    emit message(QString("refused: ") + e.what());
  }
  ++applied_;
}

void SimWorker::remember_positions() {
  const auto& x = world_->x();
  const auto& y = world_->y();
  if (int(ring_x_.size()) < kRingSlots) {
    ring_x_.push_back(x);
    ring_y_.push_back(y);
    ring_step_.push_back(world_->step_count());
    ring_bar_force_.push_back(world_->observe().bar_force_N);
    return;
  }
  // Rotate: drop the oldest, keep the vectors' capacity.
  std::rotate(ring_x_.begin(), ring_x_.begin() + 1, ring_x_.end());
  std::rotate(ring_y_.begin(), ring_y_.begin() + 1, ring_y_.end());
  std::rotate(ring_step_.begin(), ring_step_.begin() + 1, ring_step_.end());
  std::rotate(ring_bar_force_.begin(), ring_bar_force_.begin() + 1, ring_bar_force_.end());
  ring_x_.back() = x;
  ring_y_.back() = y;
  ring_step_.back() = world_->step_count();
  ring_bar_force_.back() = world_->observe().bar_force_N;
}

// Positions one whole interval before the newest ring entry (the oldest), if the ring is full.
const std::vector<double>* SimWorker::positions_before() const {
  if (int(ring_x_.size()) < kRingSlots) return nullptr;
  return &ring_x_.front();
}

void SimWorker::publish() {
  Snapshot& s = snapshots_.back();
  const pillar::Params& p = world_->params();
  const double D = p.diameter_large_m;
  const pillar::StudyUnits units(p);
  const pillar::Observables o = world_->observe();
  s.sequence = ++sequence_;
  s.step = o.step;
  s.time_s = o.time_s;
  s.strain = o.strain;
  s.stress_mgmu_per_D = o.stress_N_per_m / units.stress_N_per_m;
  s.bar_force_mgmu = o.bar_force_N / units.force_N;
  s.field = field_;
  s.running = playing_;
  s.steps_per_second = steps_per_second_;
  // The field on screen, and nothing else (force work only in force views, the affine fit only
  // for J2 and D2min). Interval fields use the ring: from one interval ago to the newest entry.
  pillar::WorldState now = world_->state();
  const bool interval_field = render::field_needs_interval(field_);
  const std::vector<double>* before = positions_before();
  if (interval_field && before) {
    pillar::WorldState earlier = now;
    earlier.x_m = ring_x_.front();
    earlier.y_m = ring_y_.front();
    earlier.step = ring_step_.front();
    now.x_m = ring_x_.back();
    now.y_m = ring_y_.back();
    now.step = ring_step_.back();
    s.scene = render::build_scene(earlier, &now, field_, chains_);
    // Draw the current positions with the values of the last complete interval.
    for (int i = 0; i < world_->size(); ++i) {
      s.scene.xy[2 * i] = float(world_->x()[i] / D);
      s.scene.xy[2 * i + 1] = float(world_->y()[i] / D);
    }
  } else {
    s.scene = render::build_scene(now, nullptr, interval_field ? render::Field::Species : field_, chains_);
    if (interval_field) std::fill(s.scene.value.begin(), s.scene.value.end(), NAN);  // not yet
  }
  s.interval_R_over_vc = kIntervalTau;
  s.xy_before.clear();
  if (inspector_ && before) {
    s.xy_before.resize(2 * size_t(world_->size()));
    for (int i = 0; i < world_->size(); ++i) {
      s.xy_before[2 * i] = float(ring_x_.front()[i] / D);
      s.xy_before[2 * i + 1] = float(ring_y_.front()[i] / D);
    }
  }
  snapshots_.publish();
  emit snapshot_published();
}

void SimWorker::run() {
  auto last_publish = Clock::now() - std::chrono::seconds(1), last_samples = Clock::now();
  std::int64_t slice = 50;
  bool dirty = true;
  while (!stop_) {
    while (auto c = commands_.pop()) {
      apply(*c);
      dirty = true;
    }
    if (world_ && playing_) {
      const auto t0 = Clock::now();
      try {
        // Stop exactly at the next ring entry, so that intervals are whole.
        const std::int64_t ring_every = std::max<std::int64_t>(1, interval_steps_ / (kRingSlots - 1));
        const std::int64_t to_ring = ring_every - world_->step_count() % ring_every;
        const std::int64_t n = std::min(slice, to_ring);
        world_->advance(n);
        const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        steps_per_second_ = seconds > 0 ? 0.9 * steps_per_second_ + 0.1 * (n / seconds) : steps_per_second_;
        // Slices of about 10 ms keep commands responsive at any N.
        if (seconds < 0.005) slice = std::min<std::int64_t>(slice * 2, 1 << 20);
        else if (seconds > 0.02) slice = std::max<std::int64_t>(slice / 2, 1);
        if (world_->step_count() % ring_every == 0) {
          remember_positions();
          const pillar::Params& p = world_->params();
          const pillar::StudyUnits units(p);
          const pillar::Observables o = world_->observe();
          double kappa = NAN;
          if (int(ring_x_.size()) == kRingSlots) {
            const double dt = double(ring_step_.back() - ring_step_.front()) * p.dt_s;
            double p_gs = 0;
            for (int i = 0; i < world_->size(); ++i) {
              const double m = packing_.species[i] == pillar::Species::Large ? p.mass_large_kg : p.mass_small_kg;
              p_gs += m * p.gravity_m_per_s2 * p.mu_substrate *
                      std::hypot(ring_x_.back()[i] - ring_x_.front()[i], ring_y_.back()[i] - ring_y_.front()[i]) / dt;
            }
            const double f_mean = 0.5 * (ring_bar_force_.front() + ring_bar_force_.back());
            kappa = f_mean > 0 ? p_gs / (f_mean * p.bar_velocity_m_per_s()) : NAN;
          }
          pending_.push_back({o.strain, o.stress_N_per_m / units.stress_N_per_m, o.bar_force_N / units.force_N, kappa});
        }
        dirty = true;
      } catch (const pillar::BlowUpError& e) {
        playing_ = false;
        emit message(QString("stopped: ") + e.what());
      }
    } else {
      QThread::msleep(5);
    }
    const auto now = Clock::now();
    if (world_ && dirty && now - last_publish > std::chrono::milliseconds(16)) {
      publish();
      last_publish = now;
      dirty = playing_;
    }
    if (!pending_.isEmpty() && now - last_samples > std::chrono::milliseconds(100)) {
      emit samples_ready(pending_);
      pending_.clear();
      last_samples = now;
    }
  }
}

}  // namespace sim
