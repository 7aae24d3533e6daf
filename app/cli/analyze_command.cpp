// `analyze`: the measurements of docs/model.md §4 from a saved trajectory, written to a sidecar file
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
#include "crossover_cloud.h"
#include "trajectory_index.h"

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
  TrajectoryIndex ctx(path);
  pillar::TrajectoryReader& reader = ctx.reader();
  const pillar::WorldState first = ctx.frame(0);
  const pillar::Params& p = ctx.params();
  const double D = p.diameter_large_m, R = 0.5 * D, R2 = R * R;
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
  const std::vector<std::int64_t> chosen = ctx.chosen_frames(parse_list(args.get("strains").value_or("")));
  auto tau_of = [&](const char* key, double fallback) {
    auto v = args.get(key);
    return v ? parse_fraction(*v) : fallback;
  };
  const auto& u = ctx.units();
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
    const double tau = tau_of("velocity-dt", 2.0 / 15);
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
    const double tau = tau_of("affine-dt", 2.0 / 15);
    const std::int64_t m = ctx.frames_apart(tau, "the affine fit");
    for (std::int64_t a : chosen) {
      if (a + m >= ctx.frame_count()) continue;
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
    const double tau = tau_of("shear-dt", 8.0 / 15);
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
    const CrossoverCloud cloud = collect_crossover_cloud(ctx);
    if (!cloud.missing.empty()) {
      std::cerr << "note: crossover intervals (R/v_c) not fully available:";
      for (const auto& m : cloud.missing) std::cerr << " " << m;
      std::cerr << "; " << cloud.advice << "\n";
    }
    const auto& cloud_eta = cloud.eta_s;
    const auto& cloud_d2 = cloud.d2min_R2;
    const auto& cloud_dt = cloud.dt_R_over_vc;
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
