#include "pillar/world.h"

#include <algorithm>
#include <thread>
#include <cmath>
#include <numeric>

#include "pillar/errors.h"
#include "run_gaps.h"
#include "world_impl.h"

namespace pillar {

void GrainState::resize(int n) {
  for (auto* v : {&x, &y, &vx, &vy, &omega, &fx, &fy, &torque, &ext_fx, &ext_fy, &ext_torque,
                  &radius, &mass, &inv_mass, &inv_inertia, &friction_force, &friction_torque,
                  &stick_omega, &ut_top, &ut_bottom}) {
    reserve_with_tail_room(*v, size_t(n));
    v->assign(n, 0.0);
  }
  reserve_with_tail_room(at_rest, size_t(n));
  at_rest.assign(n, 0);
  species.assign(n, Species::Large);
  id.assign(n, 0);
}

namespace {

WorldState state_from_packing(const Params& params, const Packing& pk) {
  if (pk.n != int(pk.x_m.size()) || pk.x_m.size() != pk.y_m.size() ||
      pk.x_m.size() != pk.radius_m.size() || pk.x_m.size() != pk.species.size())
    throw ParamError("packing arrays have inconsistent sizes");
  if (params.n_grains != pk.n)
    throw ParamError("the packing has " + std::to_string(pk.n) + " grains but N = " +
                     std::to_string(params.n_grains) + " was asked for");
  WorldState s;
  s.params = params;
  s.width0_m = pk.width0_m;
  s.height0_m = pk.height0_m;
  s.bar_bottom_y_m = pk.bar_bottom_y_m;
  s.bar_top_y0_m = pk.bar_top_y_m;
  const int n = pk.n;
  s.x_m = pk.x_m;
  s.y_m = pk.y_m;
  s.radius_m = pk.radius_m;
  s.species = pk.species;
  s.id.resize(n);
  std::iota(s.id.begin(), s.id.end(), 0);
  for (auto* v : {&s.vx_m_per_s, &s.vy_m_per_s, &s.omega_rad_per_s, &s.fx_N, &s.fy_N,
                  &s.torque_N_m, &s.ut_top_m, &s.ut_bottom_m})
    v->assign(n, 0.0);
  return s;
}

}  // namespace

void World::Impl::init_from(const WorldState& s) {
  params = s.params;
  validate(params);
  const int n = int(s.x_m.size());
  if (n != params.n_grains) throw ParamError("state has " + std::to_string(n) + " grains, N = " +
                                              std::to_string(params.n_grains));
  g.resize(n);
  choose_force_block();
  blocks_valid = false;
  g.x = s.x_m;
  g.y = s.y_m;
  g.vx = s.vx_m_per_s;
  g.vy = s.vy_m_per_s;
  g.omega = s.omega_rad_per_s;
  g.fx = s.fx_N;
  g.fy = s.fy_N;
  g.torque = s.torque_N_m;
  g.radius = s.radius_m;
  g.species = s.species;
  g.id = s.id;
  g.ut_top = s.ut_top_m;
  g.ut_bottom = s.ut_bottom_m;
  for (int i = 0; i < n; ++i) {
    g.mass[i] = g.species[i] == Species::Large ? params.mass_large_kg : params.mass_small_kg;
    g.inv_mass[i] = 1.0 / g.mass[i];
    g.inv_inertia[i] = 1.0 / (0.5 * g.mass[i] * g.radius[i] * g.radius[i]);
    // The same expressions as the substrate stage had per step, so the same bits.
    const double g_mu = params.gravity_m_per_s2 * params.mu_substrate;
    g.friction_force[i] = g.mass[i] * g_mu;
    g.friction_torque[i] = (2.0 / 3.0) * g.friction_force[i] * g.radius[i];
    g.stick_omega[i] = 4.0 * g_mu * params.dt_s / (3.0 * g.radius[i]);
  }
  width0 = s.width0_m;
  height0 = s.height0_m;
  bar_bottom_y = s.bar_bottom_y_m;
  bar_top_y0 = s.bar_top_y0_m;
  step = s.step;
  // A state past step 0 carries the engine's own post-substrate forces (a saved frame), so its
  // zero forces and velocities mean "stuck" and grains may sleep from the first step on, as in
  // the run that saved it. A packing (step 0) has no forces yet.
  forces_trusted = s.step > 0;
  bar_work = s.bar_work_J;
  bar_force = s.bar_force_N;
  update_bar_position();
  rebuild();
  pairs.restore(s.contacts);
  for (Pair& c : pairs.pairs()) {
    if (!std::isnan(c.ut_signed)) continue;
    // A format 1 file without the signed length (docs/file-formats.md): u lies along
    // t = (-ny, nx) already, so its length signed by u·t is the signed length.
    const double dx = g.x[c.i] - g.x[c.j], dy = g.y[c.i] - g.y[c.j], r = std::hypot(dx, dy);
    const double along_t = r > 0 ? (-dy * c.ut_x + dx * c.ut_y) / r : 0.0;
    c.ut_signed = std::copysign(std::hypot(c.ut_x, c.ut_y), along_t);
  }
}

World::World(const Params& params, const Packing& packing) : impl_(std::make_unique<Impl>()) {
  validate(params);
  impl_->init_from(state_from_packing(params, packing));
}

World::World(const WorldState& state) : impl_(std::make_unique<Impl>()) { impl_->init_from(state); }

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

WorldState World::state() const {
  WorldState s;
  copy_state_into(s, true);
  return s;
}

void World::copy_state_into(WorldState& s, bool with_contacts) const {
  const Impl& w = *impl_;
  s.params = w.params;
  s.width0_m = w.width0;
  s.height0_m = w.height0;
  s.bar_bottom_y_m = w.bar_bottom_y;
  s.bar_top_y0_m = w.bar_top_y0;
  s.step = w.step;
  s.bar_work_J = w.bar_work;
  s.bar_force_N = w.bar_force;
  s.x_m = w.g.x;
  s.y_m = w.g.y;
  s.vx_m_per_s = w.g.vx;
  s.vy_m_per_s = w.g.vy;
  s.omega_rad_per_s = w.g.omega;
  s.fx_N = w.g.fx;
  s.fy_N = w.g.fy;
  s.torque_N_m = w.g.torque;
  s.radius_m = w.g.radius;
  s.species = w.g.species;
  s.id = w.g.id;
  s.ut_top_m = w.g.ut_top;
  s.ut_bottom_m = w.g.ut_bottom;
  if (with_contacts) s.contacts = w.pairs.records();
  else s.contacts.clear();
}

Observables World::observe() const {
  const Impl& w = *impl_;
  Observables o;
  o.step = w.step;
  o.time_s = time_s();
  o.strain = strain();
  o.bar_top_y_m = w.bar_top_y;
  o.bar_force_N = w.bar_force;
  o.bar_work_J = w.bar_work;
  // W (our choice): extent of the grains whose top lies within one D of the top bar.
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < w.g.size(); ++i) {
    if (w.g.y[i] + w.g.radius[i] < w.bar_top_y - w.params.diameter_large_m) continue;
    lo = std::min(lo, w.g.x[i] - w.g.radius[i]);
    hi = std::max(hi, w.g.x[i] + w.g.radius[i]);
  }
  o.width_m = hi > lo ? hi - lo : 0.0;
  o.stress_N_per_m = o.width_m > 0 ? o.bar_force_N / o.width_m : 0.0;
  return o;
}

Energies World::energies() const {
  const Impl& w = *impl_;
  const GrainState& g = w.g;
  Energies e;
  for (int i = 0; i < g.size(); ++i) {
    e.kinetic_J += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) +
                   0.25 * g.mass[i] * g.radius[i] * g.radius[i] * g.omega[i] * g.omega[i];
  }
  const double kn = w.params.k_n_N_per_m, kt = w.params.k_t_N_per_m();
  for (const Pair& c : w.pairs.pairs()) {
    const double dx = g.x[c.i] - g.x[c.j], dy = g.y[c.i] - g.y[c.j];
    const double delta = g.radius[c.i] + g.radius[c.j] - std::sqrt(dx * dx + dy * dy);
    if (delta > 0) e.normal_spring_J += 0.5 * kn * delta * delta;
    e.shear_spring_J += 0.5 * kt * (c.ut_x * c.ut_x + c.ut_y * c.ut_y);
  }
  if (w.bars_active) {
    for (int i = 0; i < g.size(); ++i) {
      const double dt_top = g.radius[i] - (w.bar_top_y - g.y[i]);
      const double dt_bot = g.radius[i] - (g.y[i] - w.bar_bottom_y);
      if (dt_top > 0) e.normal_spring_J += kn * dt_top * dt_top;  // 1/2 (2 k_n) delta^2
      if (dt_bot > 0) e.normal_spring_J += kn * dt_bot * dt_bot;
      e.shear_spring_J += kt * (g.ut_top[i] * g.ut_top[i] + g.ut_bottom[i] * g.ut_bottom[i]);
    }
  }
  return e;
}

const Params& World::params() const { return impl_->params; }
int World::size() const { return impl_->g.size(); }
std::int64_t World::step_count() const { return impl_->step; }
double World::time_s() const { return double(impl_->step) * impl_->params.dt_s; }
double World::strain() const { return (impl_->bar_top_y0 - impl_->bar_top_y) / impl_->height0; }
double World::bar_top_y_m() const { return impl_->bar_top_y; }
double World::bar_bottom_y_m() const { return impl_->bar_bottom_y; }
double World::width0_m() const { return impl_->width0; }
double World::height0_m() const { return impl_->height0; }
const StepProfile& World::profile() const { return impl_->profile; }
const std::vector<double>& World::x() const { return impl_->g.x; }
const std::vector<double>& World::y() const { return impl_->g.y; }
const std::vector<double>& World::vx() const { return impl_->g.vx; }
const std::vector<double>& World::vy() const { return impl_->g.vy; }
const std::vector<double>& World::omega() const { return impl_->g.omega; }
const std::vector<double>& World::fx() const { return impl_->g.fx; }
const std::vector<double>& World::fy() const { return impl_->g.fy; }
const std::vector<double>& World::radius() const { return impl_->g.radius; }

void World::set_threads(int threads, int min_grains, int block_grains, int min_awake) {
  impl_->blocked_min_grains = min_grains;
  impl_->force_block_asked = block_grains > 0 ? std::max(16, block_grains) : 0;
  impl_->choose_force_block();
  impl_->threaded_min_awake = min_awake;
  impl_->blocks_valid = false;
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  impl_->pool = &shared_pool(std::clamp(threads, 1, 64));
}

bool World::force_sum_blocked() const { return impl_->blocked_step() && impl_->blocked.reach_ok; }

int World::threads() const { return impl_->pool ? impl_->pool->size() : 1; }
void World::set_adaptive_step(bool on) {
  impl_->adaptive_step = on;
  impl_->pool_allowed = impl_->sleep_allowed = true;
}
void World::set_thread_balancing(bool on) { impl_->split.set_balancing(on); }
std::vector<int> World::blocks_per_thread() const {
  const ThreadSplit& split = impl_->split;
  std::vector<int> blocks;
  if (impl_->pooled_steps == 0) return blocks;
  for (int s = 0; s < split.slices(); ++s) blocks.push_back(split.end_block(s) - split.first_block(s));
  return blocks;
}
std::int64_t World::pooled_step_count() const { return impl_->pooled_steps; }

void World::set_sleeping(bool on) { impl_->sleeping = on; }
void World::set_step_runs(bool on) { impl_->pooled_runs = on; }
std::int64_t World::steps_in_runs() const { return impl_->steps_in_runs; }
void World::set_run_gaps(bool on, int max_grains) {
  impl_->run_gaps_on = on;
  impl_->run_gaps_max_grains = max_grains;
}
std::int64_t World::steps_in_gapped_runs() const { return impl_->steps_in_gapped_runs; }
void World::set_wide_simd(bool on) { impl_->wide_simd = on; }
void World::set_sign_by_select_from(std::int64_t listed_pairs) { impl_->sign_by_select_min_pairs = listed_pairs; }
void World::set_touching_first_from(std::int64_t listed_pairs) { impl_->touching_first_min_pairs = listed_pairs; }
bool World::wide_simd() const { return impl_->wide_simd && cpu_has_avx2(); }
bool World::sleeping() const { return impl_->sleeping; }
int World::asleep_count() const { return impl_->asleep_count; }
std::int64_t World::asleep_grain_steps() const { return impl_->asleep_grain_steps; }
std::int64_t World::sleepable_grain_steps() const { return impl_->sleepable_grain_steps; }
void World::wake_all() { impl_->forces_trusted = false; }

int World::pair_list_size() const { return int(impl_->pairs.pairs().size()); }

namespace {
template <class V>
std::size_t capacity_bytes(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}
}  // namespace

// Every per-grain or per-pair array of World::Impl (keep in step with world_impl.h).
std::size_t World::memory_bytes() const {
  const Impl& w = *impl_;
  const GrainState& g = w.g;
  std::size_t bytes = sizeof(Impl) + w.pairs.memory_bytes();
  for (const auto* v : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque, &g.ext_fx,
                        &g.ext_fy, &g.ext_torque, &g.radius, &g.mass, &g.inv_mass, &g.inv_inertia,
                        &g.friction_force, &g.friction_torque, &g.stick_omega,
                        &g.ut_top, &g.ut_bottom, &w.x_ref, &w.y_ref, &w.blocked.spill,
                        &w.bar_fn_top, &w.bar_fn_top_odd})
    bytes += capacity_bytes(*v);
  for (const auto* v : {&g.id, &w.moving, &w.awake, &w.near_top, &w.near_bottom, &w.incidence.start,
                        &w.incidence.entries, &w.blocked.pair_start})
    bytes += capacity_bytes(*v);
  bytes += capacity_bytes(g.species) + capacity_bytes(g.at_rest) + capacity_bytes(w.stuck) + capacity_bytes(w.asleep);
  return bytes;
}

int World::contact_count() const {
  const GrainState& g = impl_->g;
  int count = 0;
  for (const Pair& c : impl_->pairs.pairs()) {
    const double dx = g.x[c.i] - g.x[c.j], dy = g.y[c.i] - g.y[c.j];
    const double rs = g.radius[c.i] + g.radius[c.j];
    count += dx * dx + dy * dy < rs * rs;
  }
  return count;
}

void World::set_velocity(int i, double vx, double vy, double omega) {
  impl_->g.vx.at(i) = vx;
  impl_->g.vy.at(i) = vy;
  impl_->g.omega.at(i) = omega;
  impl_->forces_trusted = false;
}

void World::set_external_force(int i, double fx, double fy, double torque) {
  GrainState& g = impl_->g;
  g.ext_fx.at(i) = fx;
  g.ext_fy.at(i) = fy;
  g.ext_torque.at(i) = torque;
  g.has_external = true;
  impl_->forces_trusted = false;
}

void World::remove_bars() {
  impl_->bars_active = false;
  impl_->forces_trusted = false;
  std::fill(impl_->g.ut_top.begin(), impl_->g.ut_top.end(), 0.0);
  std::fill(impl_->g.ut_bottom.begin(), impl_->g.ut_bottom.end(), 0.0);
}

Packing packing_from_state(const WorldState& s) {
  Packing p;
  p.n = int(s.x_m.size());
  p.seed = s.params.seed;
  p.x_m = s.x_m;
  p.y_m = s.y_m;
  p.radius_m = s.radius_m;
  p.species = s.species;
  p.width0_m = s.width0_m;
  p.height0_m = s.height0_m;
  p.bar_bottom_y_m = s.bar_bottom_y_m;
  p.bar_top_y_m = s.bar_top_y0_m;
  return p;
}

Packing packing_from_grains(const std::vector<double>& x_m, const std::vector<double>& y_m,
                            const std::vector<double>& radius_m,
                            const std::vector<Species>& species) {
  Packing p;
  p.n = int(x_m.size());
  p.x_m = x_m;
  p.y_m = y_m;
  p.radius_m = radius_m;
  p.species = species;
  double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
  for (int i = 0; i < p.n; ++i) {
    xl = std::min(xl, x_m[i] - radius_m[i]);
    xh = std::max(xh, x_m[i] + radius_m[i]);
    yl = std::min(yl, y_m[i] - radius_m[i]);
    yh = std::max(yh, y_m[i] + radius_m[i]);
  }
  p.width0_m = xh - xl;
  p.bar_bottom_y_m = yl;
  p.bar_top_y_m = yh;
  p.height0_m = yh - yl;
  return p;
}

}  // namespace pillar
