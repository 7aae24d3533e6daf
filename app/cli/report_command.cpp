// `report`: a folder of publication-ready figures (PNG and PDF) from one or more trajectories:
// stress-strain, g(r), the crossover cloud with its fit, kappa, boundaries overlaid, flow stress
// vs W0, p(x/W), and grain maps of v, J2, D2min and F_n at chosen strains.
#include <QApplication>
#include <QDir>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli_args.h"
#include "commands.h"
#include "crossover_cloud.h"
#include "grain_map.h"
#include "pillar/errors.h"
#include "pillar/measure.h"
#include "plot_figure.h"
#include "qt_messages.h"
#include "trajectory_index.h"

namespace cli {

namespace {

const char* kReportHelp = R"(usage: pillarlab-cli report <run.h5> [more.h5 ...] [options]

Writes figures as PNG and PDF into a folder (default <first run>.report/). Curves of all runs
are overlaid; grain maps, g(r), p(x/W) and the crossover come from the first run.

  --out <dir>          output folder
  --strains <list>     strains for maps and p(x/W) (default: every 0.05 and the last frame)
  --boundary-strain <e> strain at which boundaries are compared (default 0.1, or the largest
                       strain all runs reach)
  --colormap <name>    viridis (default), magma, gray
  --interval <tau>     interval of v, J2 and D2min maps in R/v_c (default 2/15)
)";

}  // namespace

// QCustomPlot and QPainter need a QApplication; without a display it runs offscreen.
void ensure_gui_application() {
  if (QCoreApplication::instance()) return;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  report::drop_qt_runtime_dir_note();
  static int argc = 1;
  static char name[] = "pillarlab-cli";
  static char* argv[] = {name, nullptr};
  static QApplication app(argc, argv);
}

namespace {

QString run_name(const std::string& path) { return QString::fromStdString(std::filesystem::path(path).stem().string()); }

QString strain_tag(double e) { return QString("e%1").arg(e, 0, 'f', 4); }

}  // namespace

int report_command(const std::vector<std::string>& words) {
  Args args(words, {"help", "quiet"});
  if (args.flag("help")) {
    std::cout << kReportHelp;
    return 0;
  }
  args.check_known({"out", "strains", "boundary-strain", "colormap", "interval"}, false);
  if (args.positional().empty()) throw UsageError("report needs at least one trajectory (see --help)");
  ensure_gui_application();
  std::vector<std::unique_ptr<TrajectoryIndex>> runs;
  for (const auto& p : args.positional()) runs.push_back(std::make_unique<TrajectoryIndex>(p));
  std::filesystem::path first_path(args.positional()[0]);
  const QString out = QString::fromStdString(args.get("out").value_or((first_path.parent_path() / first_path.stem()).string() + ".report"));
  if (!QDir().mkpath(out)) throw pillar::FileError("cannot create folder '" + out.toStdString() + "'");
  const report::Colormap cmap = report::colormap_from_name(QString::fromStdString(args.get("colormap").value_or("viridis")));
  QStringList written;
  auto save = [&](const report::PlotSpec& spec, const QString& name) {
    QString error;
    if (!report::save_plot(spec, out + "/" + name, &error)) throw pillar::FileError(error.toStdString());
    written << name + ".png/.pdf";
  };
  TrajectoryIndex& main_run = *runs.front();
  const pillar::Params& p0 = main_run.params();
  const double D = p0.diameter_large_m, R = 0.5 * D;

  {  // stress-strain, kappa and flow stress vs W0, all runs
    report::PlotSpec ss{"Stress-strain", "strain", "stress [m g mu / D]"};
    report::PlotSpec kap{"Substrate dissipation", "strain", "kappa = P_gs / P_in"};
    report::PlotSpec flow{"Flow stress vs pillar width", "W0 [D]", "<sigma>, 0.05 <= strain <= 0.2 [m g mu / D]"};
    report::Series flow_points{"", {}, {}, report::Series::Points, QColor(0, 114, 178), 8};
    for (auto& run : runs) {
      const auto samples = run->reader().samples();
      report::Series s{run_name(run->path())};
      for (const auto& o : samples) {
        s.x.push_back(o.strain);
        s.y.push_back(o.stress_N_per_m / run->units().stress_N_per_m);
      }
      ss.series.push_back(s);
      report::Series k{run_name(run->path())};
      try {
        for (auto [a, b] : run->pairs(run->frames_apart(2.0 / 15, "kappa"))) {
          k.x.push_back(0.5 * (run->strain_of(a) + run->strain_of(b)));
          k.y.push_back(pillar::measure::substrate_dissipation_fraction(run->frame(a), run->frame(b)));
        }
        kap.series.push_back(k);
      } catch (const pillar::ParamError& e) {
        kap.notes << run_name(run->path()) + ": frames too sparse for kappa";
        std::cerr << "note: " << e.what() << "\n";
      }
      const double fs = pillar::measure::average_flow_stress_N_per_m(samples);
      if (std::isfinite(fs)) {
        flow_points.x.push_back(run->width0_m() / run->params().diameter_large_m);
        flow_points.y.push_back(fs / run->units().stress_N_per_m);
        flow.notes << QString("%1: W0 = %2 D, <sigma> = %3").arg(run_name(run->path())).arg(flow_points.x.back(), 0, 'f', 1).arg(flow_points.y.back(), 0, 'f', 2);
      } else {
        flow.notes << run_name(run->path()) + ": does not reach strain 0.05";
      }
    }
    flow.series.push_back(flow_points);
    save(ss, "stress_strain");
    save(kap, "kappa");
    save(flow, "flow_stress_vs_W0");
  }
  {  // boundaries at a common strain
    double common = 1.0;
    for (auto& run : runs) common = std::min(common, run->strain_of(run->frame_count() - 1));
    const double e = args.has("boundary-strain") ? args.number("boundary-strain", 0.1) : std::min(0.1, common);
    report::PlotSpec b{QString("Pillar boundary at strain %1").arg(e, 0, 'f', 3), "x / W0", "y / W0"};
    b.equal_aspect = true;
    int k = 0;
    for (auto& run : runs) {
      const auto& f = run->frame(run->frame_near(e));
      const auto bd = pillar::measure::boundary(f);
      report::Series left{run_name(run->path()) + QString(" (N = %1)").arg(f.x_m.size()), bd.left_over_W0, bd.y_over_W0, report::Series::Curve, report::palette(k)};
      report::Series right{"", bd.right_over_W0, bd.y_over_W0, report::Series::Curve, report::palette(k)};
      b.series.push_back(left);
      b.series.push_back(right);
      ++k;
    }
    save(b, "boundaries");
  }
  const auto chosen = main_run.chosen_frames(parse_list(args.get("strains").value_or("")));
  {  // g(r) of the packing, p(x/W)
    const auto& f0 = main_run.frame(0);
    const auto g = pillar::measure::radial_distribution(f0.x_m, f0.y_m, f0.species, D);
    report::PlotSpec gr{"Radial distribution of the packing", "r [D]", "g(r)"};
    gr.series = {{"small grain at centre", g.r_D, g.g_small}, {"large grain at centre", g.r_D, g.g_large}};
    save(gr, "gr");
    report::PlotSpec pr{"Contact pressure along the top bar", "x / W", "p [m g mu / D]"};
    for (std::int64_t k : chosen) {
      const auto prof = pillar::measure::top_bar_pressure(main_run.frame(k));
      report::Series s{QString("strain %1").arg(main_run.strain_of(k), 0, 'f', 3), prof.x_over_W, {}};
      for (double v : prof.p_N_per_m) s.y.push_back(v / main_run.units().stress_N_per_m);
      pr.series.push_back(s);
    }
    save(pr, "pressure_profile");
  }
  try {  // crossover cloud with its fit
    const CrossoverCloud cloud = collect_crossover_cloud(main_run);
    const auto fit = pillar::measure::fit_crossover(cloud.eta_s, cloud.d2min_R2);
    report::PlotSpec c{"Ballistic-to-diffusive crossover", "eta_s", "D2min / R^2", true, true};
    report::Series pts{"grains", {}, {}, report::Series::Points, QColor(150, 150, 150), 2};
    const size_t stride = std::max<size_t>(1, cloud.eta_s.size() / 20000);
    for (size_t i = 0; i < cloud.eta_s.size(); i += stride) {
      if (cloud.eta_s[i] < 1e-8) continue;  // stuck grains: round-off strain, not fitted either
      pts.x.push_back(cloud.eta_s[i]);
      pts.y.push_back(cloud.d2min_R2[i]);
    }
    c.series.push_back(pts);
    c.series.push_back({"bin means", fit.bin_eta_s, fit.bin_d2min_R2, report::Series::Points, QColor(0, 0, 0), 7});
    report::Series model{"fit"};
    model.colour = QColor(213, 94, 0);
    for (int k = 0; k <= 200 && !fit.bin_eta_s.empty(); ++k) {
      const double e = fit.bin_eta_s.front() * std::pow(fit.bin_eta_s.back() / fit.bin_eta_s.front(), k / 200.0);
      model.x.push_back(e);
      model.y.push_back(pillar::measure::crossover_model(e, fit.theta, fit.eta_c));
    }
    c.series.push_back(model);
    c.notes << QString("Theta = %1 +- %2").arg(fit.theta, 0, 'g', 3).arg(fit.theta_error, 0, 'g', 2)
            << QString("eta_c = %1 +- %2").arg(fit.eta_c, 0, 'g', 3).arg(fit.eta_c_error, 0, 'g', 2)
            << QString("%1 points with eta_s > 1e-8%2").arg(fit.points).arg(cloud.missing.empty() ? "" : " (partial protocol)");
    save(c, "crossover");
  } catch (const pillar::ParamError& e) {
    std::cerr << "note: no crossover figure: " << e.what() << "\n";
  }
  {  // grain maps
    const double tau = args.has("interval") ? parse_fraction(*args.get("interval")) : 2.0 / 15;
    std::int64_t m = 0;
    try {
      m = main_run.frames_apart(tau, "the v, J2 and D2min maps");
    } catch (const pillar::ParamError& e) {
      std::cerr << "note: maps of F_n only: " << e.what() << "\n";
    }
    const double time_unit = R / p0.bar_velocity_m_per_s();
    for (std::int64_t k : chosen) {
      const auto& f = main_run.frame(k);
      const QString tag = strain_tag(main_run.strain_of(k));
      const QString at = QString(" at strain %1").arg(main_run.strain_of(k), 0, 'f', 3);
      auto map = [&](const std::vector<double>& v, const QString& field, const QString& title, const QString& unit, bool log) {
        report::MapStyle st{title + at, unit, cmap, log};
        for (const char* ext : {".png", ".pdf"}) {
          QString error;
          if (!report::save_grain_map(f, v, st, out + "/map_" + field + "_" + tag + ext, &error))
            throw pillar::FileError(error.toStdString());
        }
        written << "map_" + field + "_" + tag + ".png/.pdf";
      };
      const auto forces = pillar::measure::grain_forces(f);
      std::vector<double> fn(forces.fn_sum_N.size());
      for (size_t i = 0; i < fn.size(); ++i) fn[i] = forces.fn_sum_N[i] / main_run.units().force_N;
      map(fn, "Fn", "Grain-grain normal force", "F_n [m g mu]", false);
      if (m > 0 && k + m < main_run.frame_count()) {
        const auto& g = main_run.frame(k + m);
        std::vector<double> v = pillar::measure::mean_speed_m_per_s(f, g);
        for (double& x : v) x /= p0.bar_velocity_m_per_s();
        map(v, "v", "Mean speed", "|v| [v_c]", false);
        const auto fit = pillar::measure::affine_fit(f, g, 1.25 * D);
        std::vector<double> j2(fit.j2_per_s), d2(fit.d2min_m2);
        for (double& x : j2) x *= time_unit;
        for (double& x : d2) x /= R * R;
        map(j2, "J2", "Deviatoric strain rate J2", "J2 [v_c / R]", false);
        map(d2, "D2min", "Non-affine motion D2min", "D2min [R^2]", true);
      }
    }
  }
  if (!args.flag("quiet")) {
    std::cerr << "report in '" << out.toStdString() << "/':\n";
    for (const QString& w : written) std::cerr << "  " << w.toStdString() << "\n";
  }
  return 0;
}

}  // namespace cli
