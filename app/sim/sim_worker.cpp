#include "sim_worker.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <thread>
#include <utility>

#include "pillar/errors.h"
#include "pillar/measure.h"
#include "pillar/run_plan.h"
#include "headless_renderer.h"
#include "mp4_writer.h"
#include "pillar/trajectory.h"
#include "pillar/units.h"
#include "work_precision_table.h"

namespace sim {

namespace {
using Clock = std::chrono::steady_clock;

// Draws the grains where `s` has them (values may come from an interval that ended earlier).
void place_grains(render::Scene& scene, const pillar::WorldState& s) {
  const double D = s.params.diameter_large_m;
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    scene.xy[2 * i] = float(s.x_m[i] / D);
    scene.xy[2 * i + 1] = float(s.y_m[i] / D);
  }
}
// The selected grain's contacts and forces, converted to the study's units.
InspectedGrain inspect(const pillar::WorldState& s, int grain) {
  InspectedGrain out;
  if (grain < 0 || grain >= int(s.x_m.size())) return out;
  const pillar::StudyUnits units(s.params);
  const auto c = pillar::measure::grain_contacts(s, grain);
  out.grain = grain;
  for (const auto& k : c.contacts)
    out.contacts.push_back({k.partner, k.fn_N / units.force_N, k.ft_N / units.force_N, k.sliding});
  out.contact_fx_mgmu = c.contact_fx_N / units.force_N;
  out.contact_fy_mgmu = c.contact_fy_N / units.force_N;
  out.substrate_fx_mgmu = c.substrate_fx_N / units.force_N;
  out.substrate_fy_mgmu = c.substrate_fy_N / units.force_N;
  out.stuck = c.stuck;
  out.speed_vc = std::hypot(s.vx_m_per_s[grain], s.vy_m_per_s[grain]) / units.velocity_m_per_s;
  out.omega_vc_per_R = s.omega_rad_per_s[grain] * (0.5 * units.length_m) / units.velocity_m_per_s;
  return out;
}

// All cores but one, which the GUI and the software GL renderer need (from 4000 grains on; the
// trajectory does not depend on the count). On 2 cores that is one.
int engine_threads() { return std::max(1, int(std::thread::hardware_concurrency()) - 1); }

constexpr double kIntervalTau = 2.0 / 15;  // R/v_c: the study's default for v, J2, D2min
constexpr int kRingSlots = 9;              // interval / 8 apart: the newest and 8 older
// The snapshot's header: sequence, step, strain and the stress and bar force in study units.
void fill_header(Snapshot& s, std::uint64_t sequence, const pillar::Observables& o, const pillar::Params& p,
                 render::Field field, bool running, double steps_per_second) {
  const pillar::StudyUnits units(p);
  s.sequence = sequence;
  s.step = o.step;
  s.time_s = o.time_s;
  s.strain = o.strain;
  s.stress_mgmu_per_D = o.stress_N_per_m / units.stress_N_per_m;
  s.bar_force_mgmu = o.bar_force_N / units.force_N;
  s.field = field;
  s.running = running;
  s.steps_per_second = steps_per_second;
}
}  // namespace

SimWorker::SimWorker(QObject* parent) : QThread(parent) {
  qRegisterMetaType<QVector<sim::Sample>>("QVector<sim::Sample>");
  qRegisterMetaType<sim::CrossoverResult>("sim::CrossoverResult");
}

SimWorker::~SimWorker() {
  request_stop();
  wait();
}

pillar::Params SimWorker::params() const {
  std::lock_guard<std::mutex> lock(params_mutex_);
  return params_;
}

void SimWorker::stop_playing(const QString& why) {
  playing_ = false;
  emit playing_stopped();  // the Play button follows
  if (!why.isEmpty()) emit message(why);
}

std::int64_t SimWorker::steps_to_pause_strain() const {
  const double strain = pause_strain_;
  if (!(strain > 0)) return -1;  // never
  return pillar::RunPlan::steps_for_strain(world_->params(), world_->height0_m(), strain);
}

void SimWorker::start_run(const pillar::Params& p) {
  pillar::validate(p);  // throws ParamError with the reason
  const bool repack = !world_ || p.n_grains != packing_.n || p.seed != packing_.seed ||
                      p.diameter_small_m / p.diameter_large_m != params_.diameter_small_m / params_.diameter_large_m;
  pillar::Packing packing;
  if (repack) {
    const pillar::PackingOptions opt = pillar::packing_options_for(p);
    cancel_packing_ = false;
    emit packing_progress(0.0, "generating the packing");
    try {
      packing = pillar::generate_packing(
          opt, p.diameter_large_m,
          [this](double f, const std::string& s) { emit packing_progress(f, QString::fromStdString(s)); },
          [this] { return stop_ || cancel_packing_; });  // asked inside each minimisation too
    } catch (...) {
      emit packing_progress(1.0, "no new packing");  // the progress bar goes, whatever stopped it
      try {
        throw;
      } catch (const pillar::Cancelled&) {  // said as a refusal that names what goes on
        throw pillar::ParamError(world_ ? "the new packing was cancelled; the run goes on as it was"
                                        : "the packing was cancelled");
      }
    }
    emit packing_progress(1.0, "packing ready");
  } else {
    packing = packing_;
  }
  keep_as_previous();  // nothing can fail from here on
  packing_ = std::move(packing);
  world_ = std::make_unique<pillar::World>(p, packing_);
  world_->set_threads(engine_threads());
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    params_ = p;
  }
  description_ = QString("N = %1, seed %2").arg(p.n_grains).arg(p.seed);
  emit run_described(description_);
  interval_steps_ = std::max<std::int64_t>(8, std::llround(pillar::measure::interval_s(p, kIntervalTau) / p.dt_s));
  ring_x_.clear();
  ring_y_.clear();
  ring_step_.clear();
  ring_bar_force_.clear();
  pending_.clear();
  remember_positions();
  playback_ = false;
  shown_ = -1;
  timeline_.clear();
  timeline_spacing_ = interval_steps_;
  // Memory budget of about 400 MB for the timeline: ~200 B per grain and frame.
  timeline_cap_ = std::clamp<size_t>(size_t(4e8 / (200.0 * p.n_grains)), 20, 300);
  record_frame();
  emit run_reset(world_->width0_m() / p.diameter_large_m, world_->height0_m() / p.diameter_large_m);
  const QString measured = sim::WorkPrecisionTable::builtin().measured_note(p.dt_s, p.bar_speedup);
  for (const std::string& w : pillar::warnings(p)) {
    // The status bar has one line: where the error was measured, that is what the user needs.
    if (w.rfind("quasistatic", 0) == 0 && !measured.isEmpty())
      emit message(QString("warning: not quasistatic (2 k_n v dt / (m g mu) = %1, above %2); %3")
                       .arg(p.quasistatic_ratio(), 0, 'g', 2)
                       .arg(pillar::Params::kQuasistaticLimit)
                       .arg(measured));
    else
      emit message(QString::fromStdString("warning: " + w));
  }
}

void SimWorker::record_frame() {
  timeline_.push_back(world_->state());
  if (timeline_.size() > 1) emit unsaved_frames_changed(++unsaved_frames_);  // the first is the packing
  if (timeline_.size() > timeline_cap_) {  // keep frames at multiples of twice the spacing
    std::vector<pillar::WorldState> kept;
    for (size_t k = 0; k < timeline_.size(); k += 2) kept.push_back(std::move(timeline_[k]));
    timeline_ = std::move(kept);
    timeline_spacing_ *= 2;
  }
  emit_timeline();
}

void SimWorker::emit_timeline() {
  QVector<double> strains;
  for (const auto& st : timeline_) strains.push_back(pillar::measure::bar_top_y_m(st) < st.bar_top_y0_m
                                                         ? (st.bar_top_y0_m - pillar::measure::bar_top_y_m(st)) / st.height0_m
                                                         : 0.0);
  emit timeline_changed(strains);
}

namespace {

// Ends a save's or an open's progress report at 1.0 however it ends, unless its last frame
// already did: at finish(), which a save calls before it reports how it ended (the GUI's end of
// progress clears the status line), or else when it goes out of scope.
struct FileProgressEnd {
  std::function<void()> emit_end;
  bool reported_end = false;
  void finish() {
    if (!std::exchange(reported_end, true)) emit_end();
  }
  ~FileProgressEnd() { finish(); }
};

}  // namespace

void SimWorker::save(const std::string& path) {
  const QString qpath = QString::fromStdString(path);
  if (timeline_.empty()) {
    emit saved(qpath, "nothing recorded yet", false);
    return;
  }
  cancel_file_ = false;
  const QString action = "saving the run";
  FileProgressEnd progress_end{[&] { emit file_progress(action, 1.0); }};
  const bool existed = std::filesystem::exists(path);
  size_t written = 0;
  try {
    pillar::World first(timeline_.front());
    pillar::TrajectoryReplacement replacement(path, first);  // an existing file stays until the new one is whole
    pillar::TrajectoryWriter& out = replacement.writer();
    out.set_setting("frame_interval_steps", timeline_spacing_);
    out.set_setting("sample_interval_steps", timeline_spacing_);
    for (size_t k = 0; k < timeline_.size(); ++k) {
      if (cancel_file_ || stop_) throw pillar::Cancelled("the save was cancelled");
      pillar::World w(timeline_[k]);
      out.write_sample(w.observe());
      out.write_frame(timeline_[k]);
      written = k + 1;
      progress_end.reported_end = written == timeline_.size();
      emit file_progress(action, double(written) / double(timeline_.size()));  // seconds per hundred frames at large N
    }
    replacement.commit();
    unsaved_frames_ = 0;
    emit unsaved_frames_changed(0);  // before saved(): a close waiting for the save finds nothing unsaved
    emit saved(qpath, "", false);
  } catch (const pillar::Cancelled&) {  // the replacement, abandoned, removed its partial file
    progress_end.finish();
    emit saved(qpath,
               QString("cancelled after %1 of %2 frames; nothing was written%3")
                   .arg(written)
                   .arg(timeline_.size())
                   .arg(existed ? ", and the existing file is as it was" : ""),
               true);
  } catch (const std::exception& e) {
    progress_end.finish();
    emit saved(qpath, e.what(), false);
  }
}

void SimWorker::open(const std::string& path, bool play) {
  pillar::TrajectoryReader in(path);  // throws FileError with the reason; the live run stays
  if (in.frame_count() == 0) throw pillar::FileError("'" + path + "' has no complete frame");
  const auto steps = in.frame_steps();
  const std::int64_t spacing = in.setting_int("frame_interval_steps", steps.size() > 1 ? steps[1] - steps[0] : 1);
  const size_t budget = std::clamp<size_t>(size_t(4e8 / (200.0 * in.grain_count())), 20, 2000);
  const size_t stride = std::max<size_t>(1, (steps.size() + budget - 1) / budget);
  std::vector<pillar::WorldState> frames;
  const QString file_name = QString::fromStdString(std::filesystem::path(path).filename().string());
  const QString action = "opening " + file_name;
  cancel_file_ = false;
  FileProgressEnd progress_end{[&] { emit file_progress(action, 1.0); }};
  for (size_t k = 0; k < steps.size(); k += stride) {
    if (cancel_file_ || stop_)
      throw pillar::Cancelled("opening '" + path + "' was cancelled" + (world_ ? "; the run goes on as it was" : ""));
    frames.push_back(in.state(std::int64_t(k)));
    progress_end.reported_end = k + stride >= steps.size();
    emit file_progress(action, std::min(1.0, double(k + stride) / double(steps.size())));
  }
  auto world = std::make_unique<pillar::World>(frames.back());
  keep_as_previous();  // the file is read: the live run can go to the undo slot
  world_ = std::move(world);
  world_->set_threads(engine_threads());
  packing_ = pillar::packing_from_state(frames.front());  // Reset restarts from the first frame
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    params_ = world_->params();
  }
  timeline_ = std::move(frames);
  timeline_spacing_ = spacing * std::int64_t(stride);
  description_ = file_name + QString(" (N = %1, playback)").arg(world_->size());
  emit run_described(description_);
  playback_ = true;
  if (play) playing_ = true;
  else if (playing_) stop_playing({});
  shown_ = 0;
  emit run_reset(world_->width0_m() / params_.diameter_large_m, world_->height0_m() / params_.diameter_large_m);
  const pillar::StudyUnits units(params_);
  QVector<Sample> samples;
  for (const auto& o : in.samples())
    samples.push_back({o.strain, o.stress_N_per_m / units.stress_N_per_m, o.bar_force_N / units.force_N, NAN});
  // kappa between consecutive kept frames (docs/model.md §4), on the sample nearest to the later one.
  for (size_t k = 1; k < timeline_.size() && !samples.isEmpty(); ++k) {
    const pillar::WorldState& f = timeline_[k];
    const double strain = (f.bar_top_y0_m - pillar::measure::bar_top_y_m(f)) / f.height0_m;
    auto nearest = std::min_element(samples.begin(), samples.end(), [&](const Sample& a, const Sample& b) {
      return std::abs(a.strain - strain) < std::abs(b.strain - strain);
    });
    nearest->kappa = pillar::measure::substrate_dissipation_fraction(timeline_[k - 1], timeline_[k]);
  }
  emit samples_ready(samples);
  emit_timeline();
  emit shown_frame_changed(shown_);
  emit message("opened '" + QString::fromStdString(path) + "': " + QString::number(timeline_.size()) + " frames");
}

void SimWorker::swap_runs(RunRecord& other) {
  using std::swap;
  swap(world_, other.world);
  swap(packing_, other.packing);
  {
    std::lock_guard<std::mutex> lock(params_mutex_);
    swap(params_, other.params);
  }
  swap(ring_x_, other.ring_x);
  swap(ring_y_, other.ring_y);
  swap(ring_step_, other.ring_step);
  swap(ring_bar_force_, other.ring_bar_force);
  swap(interval_steps_, other.interval_steps);
  swap(sample_step_, other.sample_step);
  swap(sample_asleep_sum_, other.sample_asleep_sum);
  swap(timeline_, other.timeline);
  swap(timeline_spacing_, other.timeline_spacing);
  swap(timeline_cap_, other.timeline_cap);
  swap(shown_, other.shown);
  swap(playback_, other.playback);
  swap(unsaved_frames_, other.unsaved_frames);
  swap(description_, other.description);
  emit unsaved_frames_changed(unsaved_frames_);
  if (world_) emit run_described(description_);
}

void SimWorker::keep_as_previous() {
  if (!world_) return;
  flush_samples();  // the old run's last samples belong to its curves
  RunRecord fresh;
  swap_runs(fresh);  // the current members are a new, empty run now
  other_run_ = std::move(fresh);
  other_is_newer_ = false;
  emit_undo_state();
}

void SimWorker::flush_samples() {
  if (pending_.isEmpty()) return;
  emit samples_ready(pending_);
  pending_.clear();
}

void SimWorker::apply_swap_runs() {
  if (!other_run_) {
    emit message("nothing to undo: no restart or opened file has replaced this run");
    return;
  }
  flush_samples();
  playing_ = false;
  swap_runs(*other_run_);
  other_is_newer_ = !other_is_newer_;
  emit run_swapped(world_->width0_m() / params_.diameter_large_m, world_->height0_m() / params_.diameter_large_m);
  emit_timeline();
  emit shown_frame_changed(shown_);
  emit_undo_state();
  emit message(QString("%1 run: N = %2 at step %3, paused").arg(other_is_newer_ ? "back to the previous" : "forward to the newer")
                   .arg(world_->size()).arg(world_->step_count()));
}

void SimWorker::emit_undo_state() {
  if (!other_run_) {
    emit undo_changed(QString());
    return;
  }
  const pillar::World& w = *other_run_->world;
  const QString run = QString("%1, at strain %2").arg(other_run_->description).arg(w.observe().strain, 0, 'f', 4);
  emit undo_changed(other_is_newer_ ? "Redo restart (forward to " + run + ")" : "Undo restart (back to " + run + ")");
}

void SimWorker::export_movie(const ExportMovie& m) {
  cancel_export_ = false;
  try {
    if (timeline_.size() < 2) throw std::runtime_error("record a few frames first (play the run)");
    render::HeadlessRenderer renderer(m.width, m.height);  // OSMesa on this thread, never the GUI's
    render::Mp4Writer movie(m.path, m.width, m.height, m.fps);
    const bool interval = render::field_needs_interval(field_) || field_ == render::Field::Speed;
    auto scene_at = [&](size_t k) {
      return interval && k > 0 ? render::build_scene(timeline_[k - 1], &timeline_[k], field_, chains_)
                               : render::build_scene(timeline_[k], nullptr, field_, chains_);
    };
    const size_t first = interval ? 1 : 0;
    // One camera and one colour range for the whole movie: from the last frame.
    const render::Scene last = scene_at(timeline_.size() - 1);
    render::Camera2D cam;
    cam.fit(last, m.width, m.height, 0.08);
    const render::ColourScale colours =
        render::auto_colours(last, field_, report::Colormap::Viridis, render::field_prefers_log(field_));
    for (size_t k = first; k < timeline_.size(); ++k) {
      if (cancel_export_ || stop_) throw std::runtime_error("cancelled");
      render::Scene sc = scene_at(k);
      place_grains(sc, timeline_[k]);
      const double strain = (timeline_[k].bar_top_y0_m - pillar::measure::bar_top_y_m(timeline_[k])) / timeline_[k].height0_m;
      movie.add(renderer.render(sc, colours, QString("strain %1").arg(strain, 0, 'f', 4), chains_, &cam));
      emit movie_progress(double(k + 1) / double(timeline_.size()));
    }
    movie.finish();
    emit movie_done(QString::fromStdString(m.path), "");
  } catch (const std::exception& e) {
    emit movie_done(QString::fromStdString(m.path), e.what());
  }
}

// The study's protocol on the timeline: frames are timeline_spacing_ apart; intervals of
// {2, 4, ..., 128}/15 R/v_c and start times (2/3) R/v_c apart, as far as the frames allow.
void SimWorker::compute_crossover() {
  CrossoverResult r;
  if (timeline_.size() < 3) {
    r.note = "record more of the run first";
    emit crossover_ready(r);
    return;
  }
  const pillar::Params& p = timeline_.front().params;
  const double frame_tau = double(timeline_spacing_) * p.dt_s / pillar::measure::interval_s(p, 1.0);
  std::vector<const pillar::WorldState*> frames;
  for (const auto& st : timeline_) frames.push_back(&st);
  std::vector<int> lags;
  QStringList missing;
  for (int k = 1; k <= 64; k *= 2) {
    const int lag = int(std::lround(2.0 * k / 15 / frame_tau));
    if (lag >= 1 && lag < int(frames.size())) lags.push_back(lag);
    else missing << QString("%1/15").arg(2 * k);
  }
  const int start_frames = std::max(1, int(std::lround(2.0 / 3 / frame_tau)));
  std::vector<double> eta, d2;
  pillar::measure::crossover_cloud(frames, start_frames, lags, eta, d2);
  const auto fit = pillar::measure::fit_crossover(eta, d2);
  const size_t stride = std::max<size_t>(1, eta.size() / 20000);
  for (size_t i = 0; i < eta.size(); i += stride)
    if (eta[i] > 1e-8) {
      r.eta_s.push_back(eta[i]);
      r.d2min_R2.push_back(d2[i]);
    }
  r.bin_eta_s = QVector<double>(fit.bin_eta_s.begin(), fit.bin_eta_s.end());
  r.bin_d2min_R2 = QVector<double>(fit.bin_d2min_R2.begin(), fit.bin_d2min_R2.end());
  r.theta = fit.theta;
  r.theta_error = fit.theta_error;
  r.eta_c = fit.eta_c;
  r.eta_c_error = fit.eta_c_error;
  r.points = fit.points;
  if (!missing.isEmpty()) r.note = "intervals not yet available (R/v_c): " + missing.join(", ");
  emit crossover_ready(r);
}

void SimWorker::apply(Command& c) {
  try {
    if (std::holds_alternative<ComputeCrossover>(c)) {
      compute_crossover();
      ++applied_;
      return;
    }
    if (auto* movie = std::get_if<ExportMovie>(&c)) {
      export_movie(*movie);
      ++applied_;
      return;
    }
    if (auto* show = std::get_if<ShowFrame>(&c)) {
      shown_ = (show->index >= 0 && show->index < int(timeline_.size())) ? show->index : (playback_ ? shown_ : -1);
      emit shown_frame_changed(shown_);
      ++applied_;
      return;
    }
    if (auto* save_cmd = std::get_if<SaveRun>(&c)) {
      save(save_cmd->path);
      ++applied_;
      return;
    }
    if (auto* open_cmd = std::get_if<OpenTrajectory>(&c)) {
      open(open_cmd->path, open_cmd->play);
      ++applied_;
      return;
    }
    if (std::holds_alternative<SwapRuns>(c)) {
      apply_swap_runs();
      ++applied_;
      return;
    }
    if (auto* s = std::get_if<SetParams>(&c)) start_run(s->params);
    else if (std::holds_alternative<Reset>(c)) start_run(params());
    else if (auto* st = std::get_if<StepOnce>(&c)) {
      if (world_) world_->advance(st->steps);
    } else if (auto* f = std::get_if<SetField>(&c)) {
      field_ = f->field;
      chains_ = f->chains;
    } else if (auto* in = std::get_if<SetInspector>(&c)) {
      inspector_ = in->grain >= 0;
      inspected_grain_ = in->grain;
    }
  } catch (const pillar::BlowUpError& e) {
    stop_playing(QString("stopped: ") + e.what());
  } catch (const pillar::Cancelled& e) {  // asked for (an open): said as it is, not as a refusal
    emit message(QString::fromUtf8(e.what()));
    if (!world_) emit no_run(QString::fromUtf8(e.what()));
  } catch (const std::exception& e) {
    emit message(QString("refused: ") + e.what());
    if (!world_) emit no_run(QString::fromUtf8(e.what()));  // e.g. the first packing cancelled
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

void SimWorker::publish_recorded(int k) {
  Snapshot& s = snapshots_.back();
  const pillar::WorldState& st = timeline_[k];
  const pillar::Params& p = st.params;
  pillar::World w(st);  // observe() needs a World; cheap next to drawing
  fill_header(s, ++sequence_, w.observe(), p, field_, playing_, 0.0);
  const bool interval_field = render::field_needs_interval(field_) || field_ == render::Field::Speed;
  const pillar::WorldState* earlier = k > 0 ? &timeline_[k - 1] : nullptr;
  if (interval_field && earlier) {
    s.scene = render::build_scene(*earlier, &st, field_, chains_);
    place_grains(s.scene, st);
  } else {
    s.scene = render::build_scene(st, nullptr, field_, chains_);
  }
  s.interval_R_over_vc = double(timeline_spacing_) * p.dt_s / pillar::measure::interval_s(p, 1.0);
  s.inspected = inspect(st, inspected_grain_);
  s.xy_before.clear();
  if (inspector_ && earlier) {
    const double D = p.diameter_large_m;
    s.xy_before.resize(2 * earlier->x_m.size());
    for (size_t i = 0; i < earlier->x_m.size(); ++i) {
      s.xy_before[2 * i] = float(earlier->x_m[i] / D);
      s.xy_before[2 * i + 1] = float(earlier->y_m[i] / D);
    }
  }
  snapshots_.publish();
  emit snapshot_published();
}

void SimWorker::publish() {
  if (shown_ >= 0 && shown_ < int(timeline_.size())) {
    publish_recorded(shown_);
    return;
  }
  Snapshot& s = snapshots_.back();
  const pillar::Params& p = world_->params();
  const double D = p.diameter_large_m;
  fill_header(s, ++sequence_, world_->observe(), p, field_, playing_, steps_per_second_);
  // The field on screen, and nothing else (force work only in force views, the affine fit only
  // for J2 and D2min). Interval fields use the ring: from one interval ago to the newest entry.
  // Reused between publishes; the shear history only where forces are drawn or inspected.
  pillar::WorldState& now = publish_state_;
  world_->copy_state_into(now, render::field_needs_forces(field_) || chains_ || inspected_grain_ >= 0);
  const bool interval_field = render::field_needs_interval(field_);
  const std::vector<double>* before = positions_before();
  if (interval_field && before) {
    pillar::WorldState& earlier = publish_earlier_;
    earlier = now;  // vector assignment reuses earlier's memory
    earlier.x_m = ring_x_.front();
    earlier.y_m = ring_y_.front();
    earlier.step = ring_step_.front();
    now.x_m = ring_x_.back();
    now.y_m = ring_y_.back();
    now.step = ring_step_.back();
    s.scene = render::build_scene(earlier, &now, field_, chains_);
    // Draw the current positions with the values of the last complete interval.
    now.x_m = world_->x();
    now.y_m = world_->y();
    place_grains(s.scene, now);
  } else {
    s.scene = render::build_scene(now, nullptr, interval_field ? render::Field::Species : field_, chains_);
    if (interval_field) std::fill(s.scene.value.begin(), s.scene.value.end(), NAN);  // not yet
  }
  s.interval_R_over_vc = kIntervalTau;
  s.inspected = inspect(now, inspected_grain_);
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
    if (world_ && playing_ && (playback_ || shown_ >= 0)) {
      // Playing back the timeline: one recorded frame every 40 ms; a live run resumes live.
      if (!playback_) {
        shown_ = -1;
        emit shown_frame_changed(-1);
      } else {
        if (shown_ + 1 < int(timeline_.size())) {
          ++shown_;
        } else {
          stop_playing({});  // the last frame
        }
        emit shown_frame_changed(shown_);
        QThread::msleep(40);
      }
      dirty = true;
    } else if (world_ && playing_) {
      const auto t0 = Clock::now();
      try {
        // Stop exactly at the next ring entry, so that intervals are whole.
        const std::int64_t ring_every = std::max<std::int64_t>(1, interval_steps_ / (kRingSlots - 1));
        const std::int64_t to_ring = ring_every - world_->step_count() % ring_every;
        const std::int64_t to_frame = timeline_spacing_ - world_->step_count() % timeline_spacing_;
        const std::int64_t pause_step = steps_to_pause_strain();
        const std::int64_t to_pause = pause_step > world_->step_count() ? pause_step - world_->step_count() : slice;
        const std::int64_t n = std::min({slice, to_ring, to_frame, to_pause});
        world_->advance(n);
        const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        steps_per_second_ = seconds > 0 ? 0.9 * steps_per_second_ + 0.1 * (n / seconds) : steps_per_second_;
        // Slices of about 10 ms keep commands responsive at any N.
        if (seconds < 0.005) slice = std::min<std::int64_t>(slice * 2, 1 << 20);
        else if (seconds > 0.02) slice = std::max<std::int64_t>(slice / 2, 1);
        if (world_->step_count() % timeline_spacing_ == 0) record_frame();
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
          // Mean fraction of grains that could sleep since the last sample (whether the clock
          // skipped them or found running them faster).
          const std::int64_t asleep_sum = world_->sleepable_grain_steps(), steps_now = world_->step_count();
          double asleep = NAN;
          if (steps_now > sample_step_ && asleep_sum >= sample_asleep_sum_)
            asleep = double(asleep_sum - sample_asleep_sum_) / (double(steps_now - sample_step_) * world_->size());
          sample_asleep_sum_ = asleep_sum;
          sample_step_ = steps_now;
          pending_.push_back({o.strain, o.stress_N_per_m / units.stress_N_per_m, o.bar_force_N / units.force_N, kappa, asleep});
        }
        if (world_->step_count() == pause_step)
          stop_playing(QString("paused at strain %1, the pause strain (toolbar); Play goes on")
                           .arg(world_->observe().strain, 0, 'f', 4));
        dirty = true;
      } catch (const pillar::BlowUpError& e) {
        stop_playing(QString("stopped: ") + e.what());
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
      flush_samples();
      last_samples = now;
    }
  }
}

}  // namespace sim
