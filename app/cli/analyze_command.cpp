// `analyze`: the measurements of model.md §4 from a saved trajectory, written to a sidecar file
// run.analysis.h5 (the trajectory is never altered) and to CSV tables in run.analysis/.
// Time intervals are given in the study's R/v_c; with a bar speed-up S they mean the same bar
// travel (see measure::interval_s).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "cli_args.h"
#include "commands.h"
#include "pillar/analysis_file.h"
#include "pillar/errors.h"
#include "pillar/measure.h"
#include "pillar/trajectory.h"
#include "pillar/units.h"

namespace cli {

namespace {

namespace fs = std::filesystem;
using pillar::Column;

const char* kAnalyzeHelp = R"(usage: pillarlab-cli analyze <run.h5> [options]

Computes the study's measurements from a trajectory. Results go to <run>.analysis.h5 (HDF5
tables, a unit on every column) and to CSV files in <run>.analysis/. The trajectory is not changed.

  --measure <list>     comma-separated, default all: stress, flow-stress, velocity, affine,
                       forces, kappa, gr, boundary, pressure, shear-lines, crossover
  --strains <list>     strains for per-grain tables, boundaries and p(x/W) (default: every 0.05
                       and the last frame)
  --velocity-dt <tau>  interval for mean velocities and kappa, in R/v_c (default 2/15 = 0.1333)
  --affine-dt <tau>    interval for the affine fit maps, in R/v_c (default 2/15)
  --shear-dt <tau>     interval for shear lines, in R/v_c (default 8/15 = 0.5333)
  --out-dir <dir>      folder for the CSV tables (default <run>.analysis)
)";

struct Context {
  pillar::TrajectoryReader& reader;
  pillar::Params params;
  std::vector<std::int64_t> steps;
  std::int64_t frame_interval;
  double height0_m, radius_m;
  pillar::StudyUnits units;
  std::map<std::int64_t, pillar::WorldState> cache;

  const pillar::WorldState& frame(std::int64_t k) {
    auto it = cache.find(k);
    if (it == cache.end()) {
      if (cache.size() > 64) cache.clear();  // bound memory on long files
      it = cache.emplace(k, reader.state(k)).first;
    }
    return it->second;
  }
  double strain_of(std::int64_t k) const {
    return double(steps[k]) * params.bar_velocity_m_per_s() * params.dt_s / height0_m;
  }
  // Frames apart for an interval tau (R/v_c); explains which output interval would serve.
  std::int64_t frames_apart(double tau, const std::string& what) const {
    const double needed_steps = pillar::measure::interval_s(params, tau) / params.dt_s;
    const std::int64_t m = std::llround(needed_steps / double(frame_interval));
    if (m < 1) {
      const double every = needed_steps * params.bar_velocity_m_per_s() * params.dt_s / height0_m;
      std::ostringstream s;
      s << what << " needs frames " << tau << " R/v_c apart (" << std::llround(needed_steps)
        << " steps), but this file has a frame every " << frame_interval
        << " steps; rerun with --every " << every << " or smaller";
      throw pillar::ParamError(s.str());
    }
    return m;
  }
  // Pairs (k, k + m) whose steps are exactly m frame intervals apart.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs(std::int64_t m) const {
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    for (std::int64_t k = 0; k + m < std::int64_t(steps.size()); ++k)
      if (steps[k + m] - steps[k] == m * frame_interval) out.push_back({k, k + m});
    return out;
  }
  std::int64_t frame_near(double strain) const {
    std::int64_t best = 0;
    for (std::int64_t k = 0; k < std::int64_t(steps.size()); ++k)
      if (std::abs(strain_of(k) - strain) < std::abs(strain_of(best) - strain)) best = k;
    return best;
  }
};

std::string label(double strain) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "e%.4f", strain);
  return buf;
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = v[i] * k;
  return out;
}

double parse_tau(const Args& args, const char* key, double fallback) {
  auto v = args.get(key);
  if (!v) return fallback;
  const size_t slash = v->find('/');
  if (slash != std::string::npos) return std::stod(v->substr(0, slash)) / std::stod(v->substr(slash + 1));
  return args.number(key, fallback);
}

}  // namespace

int analyze_command(const std::vector<std::string>& words) {
  Args args(words, {"help", "quiet"});
  if (args.flag("help")) {
    std::cout << kAnalyzeHelp;
    return 0;
  }
  args.check_known({"measure", "strains", "velocity-dt", "affine-dt", "shear-dt", "out-dir"}, false);
  if (args.positional().size() != 1) throw UsageError("analyze takes one trajectory file (see --help)");
  const std::string path = args.positional()[0];
  std::set<std::string> measures;
  const std::set<std::string> all{"stress", "flow-stress", "velocity", "affine", "forces", "kappa",
                                  "gr", "boundary", "pressure", "shear-lines", "crossover"};
  {
    std::stringstream s(args.get("measure").value_or("all"));
    for (std::string m; std::getline(s, m, ',');) {
      if (m == "all") measures = all;
      else if (all.count(m)) measures.insert(m);
      else throw UsageError("unknown measurement '" + m + "' (see analyze --help)");
    }
  }
  pillar::TrajectoryReader reader(path);
  if (reader.frame_count() < 1) throw pillar::FileError("'" + path + "' has no complete frame");
  const pillar::WorldState first = reader.state(0);
  Context ctx{reader, reader.params(), reader.frame_steps(), reader.setting_int("frame_interval_steps", 1),
              first.height0_m, 0.5 * reader.params().diameter_large_m, pillar::StudyUnits(reader.params()), {}};
  const pillar::Params& p = ctx.params;
  const double D = p.diameter_large_m, R = ctx.radius_m, R2 = R * R;
  const double time_unit = R / p.bar_velocity_m_per_s();  // R/v_c in seconds of this run
  fs::path base(path);
  base.replace_extension("");
  const std::string out_dir = args.get("out-dir").value_or(base.string() + ".analysis");
  fs::create_directories(out_dir);
  pillar::AnalysisFile out(base.string() + ".analysis.h5", path);
  auto table = [&](const std::string& name, const std::vector<Column>& cols) {
    out.write_table(name, cols);
    std::string file = name;  // boundary/e0.0500 -> boundary_e0.0500.csv
    std::replace(file.begin(), file.end(), '/', '_');
    pillar::write_csv(out_dir + "/" + file + ".csv", cols);
  };
  // Strains for per-grain tables, boundaries and profiles.
  std::vector<std::int64_t> chosen;
  if (auto list = args.get("strains")) {
    std::stringstream s(*list);
    for (std::string e; std::getline(s, e, ',');) chosen.push_back(ctx.frame_near(std::stod(e)));
  } else {
    const double last = ctx.strain_of(std::int64_t(ctx.steps.size()) - 1);
    for (double e = 0.05; e <= last + 1e-9; e += 0.05) chosen.push_back(ctx.frame_near(e));
    chosen.push_back(std::int64_t(ctx.steps.size()) - 1);
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  const auto& u = ctx.units;
  std::vector<std::string> done;

  if (measures.count("stress") || measures.count("flow-stress")) {
    const auto samples = reader.samples();
    std::vector<double> e, s, f, w;
    for (const auto& o : samples) {
      e.push_back(o.strain);
      s.push_back(o.stress_N_per_m);
      f.push_back(o.bar_force_N);
      w.push_back(o.width_m);
    }
    if (measures.count("stress")) {
      table("stress_strain", {{"strain", "", e}, {"stress_N_per_m", "N m-1", s},
                              {"stress_mgmu_per_D", "m g mu / D", scaled(s, 1 / u.stress_N_per_m)},
                              {"bar_force_N", "N", f}, {"bar_force_mgmu", "m g mu", scaled(f, 1 / u.force_N)},
                              {"width_D", "D", scaled(w, 1 / D)}});
      done.push_back("stress");
    }
    if (measures.count("flow-stress")) {
      const double fs_ = pillar::measure::average_flow_stress_N_per_m(samples);
      const double last = samples.empty() ? 0 : samples.back().strain;
      table("flow_stress", {{"W0_D", "D", {first.width0_m / D}}, {"flow_stress_N_per_m", "N m-1", {fs_}},
                            {"flow_stress_mgmu_per_D", "m g mu / D", {fs_ / u.stress_N_per_m}},
                            {"strain_from", "", {0.05}}, {"strain_to", "", {std::min(0.2, last)}}});
      if (!std::isfinite(fs_))
        std::cerr << "note: the flow stress needs strains 0.05 to 0.2; this run reaches " << last << "\n";
      done.push_back("flow-stress");
    }
  }
  if (measures.count("gr")) {
    const auto g = pillar::measure::radial_distribution(first.x_m, first.y_m, first.species, D);
    table("gr", {{"r_D", "D", g.r_D}, {"g_small_centre", "", g.g_small}, {"g_large_centre", "", g.g_large}});
    done.push_back("gr");
  }
  if (measures.count("boundary") || measures.count("pressure")) {
    for (std::int64_t k : chosen) {
      const auto& s = ctx.frame(k);
      const std::string tag = label(ctx.strain_of(k));
      if (measures.count("boundary")) {
        const auto b = pillar::measure::boundary(s);
        table("boundary/" + tag, {{"y_over_W0", "W0", b.y_over_W0}, {"left_over_W0", "W0", b.left_over_W0},
                                  {"right_over_W0", "W0", b.right_over_W0}});
      }
      if (measures.count("pressure")) {
        const auto pr = pillar::measure::top_bar_pressure(s);
        table("pressure/" + tag, {{"x_over_W", "W", pr.x_over_W}, {"p_N_per_m", "N m-1", pr.p_N_per_m},
                                  {"p_mgmu_per_D", "m g mu / D", scaled(pr.p_N_per_m, 1 / u.stress_N_per_m)}});
      }
    }
    if (measures.count("boundary")) done.push_back("boundary");
    if (measures.count("pressure")) done.push_back("pressure");
  }
  if (measures.count("velocity") || measures.count("kappa")) {
    const double tau = parse_tau(args, "velocity-dt", 2.0 / 15);
    const auto pairs = ctx.pairs(ctx.frames_apart(tau, "the mean velocity"));
    std::vector<double> strain, kappa;
    for (auto [a, b] : pairs) {
      strain.push_back(0.5 * (ctx.strain_of(a) + ctx.strain_of(b)));
      kappa.push_back(pillar::measure::substrate_dissipation_fraction(ctx.frame(a), ctx.frame(b)));
      if (measures.count("velocity") && std::find(chosen.begin(), chosen.end(), a) != chosen.end()) {
        const auto v = pillar::measure::mean_speed_m_per_s(ctx.frame(a), ctx.frame(b));
        table("velocity/" + label(ctx.strain_of(a)), {{"speed_m_per_s", "m s-1", v},
                                                       {"speed_vc", "v_c", scaled(v, 1 / p.bar_velocity_m_per_s())}});
      }
    }
    if (measures.count("kappa")) {
      table("kappa", {{"strain", "", strain}, {"kappa", "", kappa}});
      done.push_back("kappa");
    }
    if (measures.count("velocity")) done.push_back("velocity");
  }
  if (measures.count("affine")) {
    const double tau = parse_tau(args, "affine-dt", 2.0 / 15);
    const std::int64_t m = ctx.frames_apart(tau, "the affine fit");
    for (std::int64_t a : chosen) {
      if (a + m >= std::int64_t(ctx.steps.size())) continue;
      const auto fit = pillar::measure::affine_fit(ctx.frame(a), ctx.frame(a + m), 1.25 * D);
      table("affine/" + label(ctx.strain_of(a)),
            {{"eta_s", "", fit.eta_s}, {"J2_vc_per_R", "v_c / R", scaled(fit.j2_per_s, time_unit)},
             {"D2min_R2", "R^2", scaled(fit.d2min_m2, 1 / R2)}});
    }
    done.push_back("affine");
  }
  if (measures.count("forces")) {
    for (std::int64_t k : chosen) {
      const auto f = pillar::measure::grain_forces(ctx.frame(k));
      std::vector<double> f_sub(f.substrate_N.size());
      const auto& s = ctx.frame(k);
      for (size_t i = 0; i < f_sub.size(); ++i) {
        const double m_i = s.species[i] == pillar::Species::Large ? p.mass_large_kg : p.mass_small_kg;
        f_sub[i] = f.substrate_N[i] / (m_i * p.gravity_m_per_s2 * p.mu_substrate);
      }
      table("forces/" + label(ctx.strain_of(k)),
            {{"Fn_sum_mgmu", "m g mu", scaled(f.fn_sum_N, 1 / u.force_N)},
             {"Fn_max_mgmu", "m g mu", scaled(f.fn_max_N, 1 / u.force_N)},
             {"Ft_sum_mgmu", "m g mu", scaled(f.ft_sum_N, 1 / u.force_N)},
             {"substrate_f_mi_g_mu", "m_i g mu", f_sub}});
    }
    done.push_back("forces");
  }
  if (measures.count("shear-lines")) {
    const double tau = parse_tau(args, "shear-dt", 8.0 / 15);
    std::vector<double> strain, angle, width, peak;
    for (auto [a, b] : ctx.pairs(ctx.frames_apart(tau, "the shear-line width"))) {
      const auto fit = pillar::measure::affine_fit(ctx.frame(a), ctx.frame(b), 1.25 * D);
      const auto line = pillar::measure::shear_line_width(ctx.frame(a).x_m, ctx.frame(a).y_m, fit.j2_per_s, D);
      strain.push_back(ctx.strain_of(a));
      angle.push_back(line.angle_deg);
      width.push_back(line.width_D);
      peak.push_back(line.peak_j2_per_s * time_unit);
    }
    table("shear_lines", {{"strain", "", strain}, {"angle_deg", "deg", angle}, {"width_D", "D", width},
                          {"peak_J2_vc_per_R", "v_c / R", peak}});
    out.write_attribute("shear_lines", "method",
                        "line of largest mean J2 within 20 deg of +-45 deg; FWHM of the J2 profile "
                        "across it above the median beyond 3 D (measure_shear_width.cpp)");
    done.push_back("shear-lines");
  }
  if (measures.count("crossover")) {
    // At least 8 start times spaced by (2/3) R/v_c, intervals {2, 4, ..., 128}/15 R/v_c.
    const std::int64_t spacing = ctx.frames_apart(2.0 / 3, "the crossover start times");
    std::vector<double> cloud_eta, cloud_d2, cloud_dt;
    int starts_used = 0;
    std::vector<std::string> skipped;
    for (int k = 1; k <= 64; k *= 2) {
      const double tau = 2.0 * k / 15;
      std::int64_t m = 0;
      try {
        m = ctx.frames_apart(tau, "the crossover");
      } catch (const pillar::ParamError&) {
        skipped.push_back(std::to_string(2 * k) + "/15");
        continue;
      }
      int starts = 0;
      for (std::int64_t a = 0; a + m < std::int64_t(ctx.steps.size()) && starts < 8; a += spacing) {
        const auto fit = pillar::measure::affine_fit(ctx.frame(a), ctx.frame(a + m), 1.25 * D);
        for (size_t i = 0; i < fit.eta_s.size(); ++i)
          if (std::isfinite(fit.d2min_m2[i])) {
            cloud_eta.push_back(fit.eta_s[i]);
            cloud_d2.push_back(fit.d2min_m2[i] / R2);
            cloud_dt.push_back(tau);
          }
        ++starts;
      }
      starts_used = std::max(starts_used, starts);
      if (starts < 8) skipped.push_back(std::to_string(2 * k) + "/15 (only " + std::to_string(starts) + " start times)");
    }
    if (!skipped.empty()) {
      std::cerr << "note: crossover intervals not fully available (in R/v_c):";
      for (const auto& s : skipped) std::cerr << " " << s;
      std::cerr << ". The full protocol needs a run to 13.2 R of bar travel (strain "
                << 13.2 * R / ctx.height0_m << ") with frames every (2/15) R/v_c (--every "
                << (2.0 / 15) * R / ctx.height0_m << ")\n";
    }
    const auto fit = pillar::measure::fit_crossover(cloud_eta, cloud_d2);
    table("crossover_cloud", {{"dt_R_over_vc", "R/v_c", cloud_dt}, {"eta_s", "", cloud_eta}, {"D2min_R2", "R^2", cloud_d2}});
    table("crossover_bins", {{"eta_s", "", fit.bin_eta_s}, {"D2min_R2", "R^2", fit.bin_d2min_R2}, {"sem_R2", "R^2", fit.bin_sem}});
    table("crossover_fit", {{"Theta", "", {fit.theta}}, {"Theta_error", "", {fit.theta_error}}, {"eta_c", "", {fit.eta_c}},
                            {"eta_c_error", "", {fit.eta_c_error}}, {"points", "", {double(fit.points)}},
                            {"converged", "", {fit.converged ? 1.0 : 0.0}}});
    std::cerr << "crossover: " << fit.points << " points, Theta = " << fit.theta << " +- " << fit.theta_error
              << ", eta_c = " << fit.eta_c << " +- " << fit.eta_c_error << (fit.converged ? "" : " (fit did not converge)") << "\n";
    done.push_back("crossover");
  }
  if (!args.flag("quiet")) {
    std::cerr << "analyzed '" << path << "':";
    for (const auto& d : done) std::cerr << " " << d;
    std::cerr << "\n  -> " << base.string() + ".analysis.h5" << " and " << out_dir << "/\n";
  }
  return 0;
}

}  // namespace cli
