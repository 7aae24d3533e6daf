#include "campaign_report.h"

#include <QDir>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <set>
#include <sstream>

#include "crossover_cloud.h"
#include "pillar/errors.h"
#include "pillar/measure.h"
#include "plot_figure.h"
#include "trajectory_index.h"

namespace cli {

void ensure_gui_application();  // report_command.cpp

namespace {

namespace fs = std::filesystem;

// What the report needs of one run.
struct RunSummary {
  const CampaignRun* run = nullptr;
  double w0_D = NAN, flow_stress = NAN, yield_strain = NAN, yield_stress = NAN;  // stress in m g mu / D
  // The slow ones, cached: kappa over 0.05 <= strain <= 0.2, the crossover fit, the shear-line width.
  double kappa = NAN, theta = NAN, theta_error = NAN, eta_c = NAN, eta_c_error = NAN, shear_width_D = NAN;
  std::vector<double> strain, stress, width_over_w0;  // the samples
};

// The yield point (a choice of this report, docs/model.md §4): the largest stress up to strain
// 0.05, at the end of the elastic rise, and its strain.
void find_yield(RunSummary& s) {
  for (size_t k = 0; k < s.strain.size() && s.strain[k] <= 0.05; ++k)
    if (!(s.stress[k] <= s.yield_stress)) {
      s.yield_stress = s.stress[k];
      s.yield_strain = s.strain[k];
    }
}

// The slow measurements of a run, from its frames where they are close enough.
void measure_slow(TrajectoryIndex& index, RunSummary& s, std::vector<std::string>& notes) {
  const double D = index.params().diameter_large_m;
  try {
    std::vector<double> k;
    for (auto [a, b] : index.pairs(index.frames_apart(2.0 / 15, "kappa"))) {
      const double e = 0.5 * (index.strain_of(a) + index.strain_of(b));
      if (e >= 0.05 && e <= 0.2) k.push_back(pillar::measure::substrate_dissipation_fraction(index.frame(a), index.frame(b)));
    }
    if (!k.empty()) s.kappa = std::accumulate(k.begin(), k.end(), 0.0) / double(k.size());
  } catch (const pillar::ParamError& e) {
    notes.push_back(s.run->name + ": no kappa (" + e.what() + ")");
  }
  try {
    const CrossoverCloud cloud = collect_crossover_cloud(index);
    const auto fit = pillar::measure::fit_crossover(cloud.eta_s, cloud.d2min_R2);
    if (fit.converged) {
      s.theta = fit.theta;
      s.theta_error = fit.theta_error;
      s.eta_c = fit.eta_c;
      s.eta_c_error = fit.eta_c_error;
    }
  } catch (const pillar::ParamError& e) {
    notes.push_back(s.run->name + ": no crossover fit (" + e.what() + ")");
  }
  try {
    std::vector<double> widths;
    for (auto [a, b] : index.pairs(index.frames_apart(8.0 / 15, "the shear-line width"))) {
      if (index.strain_of(a) < 0.05) continue;  // shear lines form after yield
      const auto fit = pillar::measure::affine_fit(index.frame(a), index.frame(b), 1.25 * D);
      const double w = pillar::measure::shear_line_width(index.frame(a).x_m, index.frame(a).y_m, fit.j2_per_s, D).width_D;
      if (std::isfinite(w)) widths.push_back(w);
    }
    if (!widths.empty()) {  // the median: single frames are noisy (docs/model.md §4)
      std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
      s.shear_width_D = widths[widths.size() / 2];
    }
  } catch (const pillar::ParamError& e) {
    notes.push_back(s.run->name + ": no shear-line width (" + e.what() + ")");
  }
}

// The cache key of a trajectory: its size and modification time.
std::string file_key(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
  return std::to_string(size) + " " + std::to_string(time);
}

bool read_cache(const std::string& file, const std::string& key, RunSummary& s) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || line != key) return false;
  double* values[] = {&s.kappa, &s.theta, &s.theta_error, &s.eta_c, &s.eta_c_error, &s.shear_width_D};
  for (double* v : values) {  // strtod, not >>, which refuses "nan"
    std::string word;
    if (!(in >> word)) return false;
    *v = std::strtod(word.c_str(), nullptr);
  }
  return true;
}

void write_cache(const std::string& file, const std::string& key, const RunSummary& s) {
  std::ofstream out(file + ".partial");
  char line[256];
  std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g\n", s.kappa, s.theta, s.theta_error, s.eta_c,
                s.eta_c_error, s.shear_width_D);
  out << key << "\n" << line;
  out.close();
  std::error_code ec;
  fs::rename(file + ".partial", file, ec);
}

double param(const CampaignRun& r, const char* key) {
  if (!std::strcmp(key, "n")) return r.params.n_grains;
  if (!std::strcmp(key, "seed")) return double(r.params.seed);
  if (!std::strcmp(key, "mu-g")) return r.params.mu_grain;
  if (!std::strcmp(key, "kn")) return r.params.k_n_N_per_m;
  return NAN;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::isfinite(v) ? buf : "";
}

}  // namespace

int campaign_report(const Campaign& c, const CampaignFolder& folder, const std::string& out, bool quiet) {
  ensure_gui_application();
  std::vector<RunSummary> runs;
  std::vector<std::string> notes;
  fs::create_directories(out + "/cache");
  for (const CampaignRun& r : c.runs) {
    if (folder.inspect(r).status != RunStatus::Done) {
      notes.push_back(r.name + ": not done, left out");
      continue;
    }
    RunSummary s;
    s.run = &r;
    TrajectoryIndex index(folder.trajectory(r));
    s.w0_D = index.width0_m() / index.params().diameter_large_m;
    const auto samples = index.reader().samples();
    for (const auto& o : samples) {
      s.strain.push_back(o.strain);
      s.stress.push_back(o.stress_N_per_m / index.units().stress_N_per_m);
      s.width_over_w0.push_back(o.width_m / index.width0_m());
    }
    s.flow_stress = pillar::measure::average_flow_stress_N_per_m(samples) / index.units().stress_N_per_m;
    find_yield(s);
    const std::string cache = out + "/cache/" + r.name + ".txt", key = file_key(folder.trajectory(r));
    if (!read_cache(cache, key, s)) {
      if (!quiet) std::fprintf(stderr, "measuring %s...\n", r.name.c_str());
      measure_slow(index, s, notes);
      write_cache(cache, key, s);
    }
    runs.push_back(std::move(s));
  }
  if (runs.empty()) {
    std::fprintf(stderr, "error: no run of '%s' is done in '%s'; run the campaign first\n", c.name.c_str(),
                 folder.dir().c_str());
    return 1;
  }
  const QString dir = QString::fromStdString(out);
  QStringList written;
  auto save = [&](report::PlotSpec& spec, const QString& name) {
    QString error;
    if (!report::save_plot(spec, dir + "/" + name, &error)) throw pillar::FileError(error.toStdString());
    written << name + ".png/.pdf";
  };
  // Which parameters the campaign varies (with more than one value among the reported runs).
  auto varies = [&](const char* key) {
    std::set<double> values;
    for (const RunSummary& s : runs) values.insert(param(*s.run, key));
    return values.size() > 1;
  };

  {  // runs.csv: one row per run
    std::ofstream csv(out + "/runs.csv");
    csv << "run,n,seed,mu_g,kn_N_per_m,speedup,dt_s,W0_D,flow_stress_mgmu_per_D,yield_strain,yield_stress_mgmu_per_D,"
           "kappa,theta,theta_error,eta_c,eta_c_error,shear_width_D\n";
    for (const RunSummary& s : runs) {
      const auto& p = s.run->params;
      csv << s.run->name << "," << p.n_grains << "," << p.seed << "," << number(p.mu_grain) << "," << number(p.k_n_N_per_m)
          << "," << number(p.bar_speedup) << "," << number(p.dt_s) << "," << number(s.w0_D) << "," << number(s.flow_stress)
          << "," << number(s.yield_strain) << "," << number(s.yield_stress) << "," << number(s.kappa) << ","
          << number(s.theta) << "," << number(s.theta_error) << "," << number(s.eta_c) << "," << number(s.eta_c_error)
          << "," << number(s.shear_width_D) << "\n";
    }
  }
  {  // flow stress against W0 with its linear fit
    report::PlotSpec flow{"Flow stress against pillar width", "W0 [D]", "<sigma>, 0.05 <= strain <= 0.2 [m g mu / D]"};
    report::Series points{"runs", {}, {}, report::Series::Points, report::palette(0), 8};
    for (const RunSummary& s : runs)
      if (std::isfinite(s.flow_stress)) {
        points.x.push_back(s.w0_D);
        points.y.push_back(s.flow_stress);
      }
    flow.series.push_back(points);
    const size_t m = points.x.size();
    std::ofstream csv(out + "/flow_stress_fit.csv");
    csv << "intercept_mgmu_per_D,slope_mgmu_per_D2,points\n";
    if (m >= 2 && *std::min_element(points.x.begin(), points.x.end()) < *std::max_element(points.x.begin(), points.x.end())) {
      const double mx = std::accumulate(points.x.begin(), points.x.end(), 0.0) / double(m);
      const double my = std::accumulate(points.y.begin(), points.y.end(), 0.0) / double(m);
      double sxy = 0, sxx = 0;
      for (size_t k = 0; k < m; ++k) {
        sxy += (points.x[k] - mx) * (points.y[k] - my);
        sxx += (points.x[k] - mx) * (points.x[k] - mx);
      }
      const double slope = sxy / sxx, intercept = my - slope * mx;
      const double lo = *std::min_element(points.x.begin(), points.x.end()), hi = *std::max_element(points.x.begin(), points.x.end());
      flow.series.push_back({"linear fit", {lo, hi}, {intercept + slope * lo, intercept + slope * hi}, report::Series::Line,
                             report::palette(1)});
      flow.notes << QString("<sigma> = %1 + %2 W0/D").arg(intercept, 0, 'g', 4).arg(slope, 0, 'g', 3);
      csv << number(intercept) << "," << number(slope) << "," << m << "\n";
    } else {
      flow.notes << "one width only: no fit";
    }
    flow.legend_corner = Qt::AlignBottom | Qt::AlignRight;
    save(flow, "flow_stress_vs_W0");
  }
  {  // W / W0 against strain, every run on one plot
    report::PlotSpec w{"Pillar width near the top bar", "strain", "W / W0"};
    w.legend_corner = Qt::AlignTop | Qt::AlignLeft;
    int k = 0;
    for (const RunSummary& s : runs)
      w.series.push_back({QString::fromStdString(s.run->name) + QString(" (N = %1)").arg(s.run->params.n_grains), s.strain,
                          s.width_over_w0, report::Series::Line, report::palette(k++)});
    save(w, "width_vs_strain");
  }
  {  // stress-strain as mean and spread over seeds: runs alike but for the seed form a group
    std::vector<std::pair<std::string, std::vector<const RunSummary*>>> groups;  // in the campaign's order
    for (const RunSummary& s : runs) {
      std::string key;
      for (const auto& [k, v] : s.run->settings)
        if (k != "seed") key += k + "=" + v + " ";
      auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
      if (it == groups.end()) it = groups.insert(groups.end(), {key, {}});
      it->second.push_back(&s);
    }
    report::PlotSpec ss{"Stress-strain over seeds (mean, and mean +- one standard deviation)", "strain",
                        "stress [m g mu / D]"};
    ss.legend_below = true;  // the curves fill the corners
    ss.legend_columns = 3;
    std::ofstream csv(out + "/stress_strain_over_seeds.csv");
    csv << "group,seeds,strain,mean_stress_mgmu_per_D,std_stress_mgmu_per_D\n";
    int g = 0;
    for (const auto& [key, members] : groups) {
      double end = 1;
      for (const RunSummary* s : members) end = std::min(end, s->strain.back());
      report::Series mean{QString("%1 (%2 seed%3)").arg(QString::fromStdString(members.front()->run->name)).arg(members.size()).arg(members.size() > 1 ? "s" : ""),
                          {}, {}, report::Series::Line, report::palette(g)};
      report::Series upper{"", {}, {}, report::Series::Line, report::palette(g), 0.8}, lower = upper;
      for (int i = 0; i <= 200; ++i) {
        const double e = end * i / 200.0;
        std::vector<double> at;
        for (const RunSummary* s : members) {  // the stress at strain e, linearly between samples
          const auto it = std::lower_bound(s->strain.begin(), s->strain.end(), e);
          const size_t j = size_t(it - s->strain.begin());
          if (j == 0) at.push_back(s->stress.front());
          else if (j >= s->strain.size()) at.push_back(s->stress.back());
          else {
            const double t = (e - s->strain[j - 1]) / (s->strain[j] - s->strain[j - 1]);
            at.push_back(s->stress[j - 1] + t * (s->stress[j] - s->stress[j - 1]));
          }
        }
        const double m = std::accumulate(at.begin(), at.end(), 0.0) / double(at.size());
        double var = 0;
        for (double v : at) var += (v - m) * (v - m);
        const double sd = at.size() > 1 ? std::sqrt(var / double(at.size() - 1)) : 0;
        mean.x.push_back(e);
        mean.y.push_back(m);
        upper.x.push_back(e);
        upper.y.push_back(m + sd);
        lower.x.push_back(e);
        lower.y.push_back(m - sd);
        csv << members.front()->run->name << "," << members.size() << "," << number(e) << "," << number(m) << "," << number(sd) << "\n";
      }
      ss.series.push_back(mean);
      if (members.size() > 1) {
        ss.series.push_back(upper);
        ss.series.push_back(lower);
      }
      ++g;
    }
    save(ss, "stress_strain_over_seeds");
  }
  // Quantities against a parameter the campaign varies: points per run.
  auto against = [&](const char* key, const QString& axis, const QString& name, const QString& title,
                     const QString& y_label, auto value, bool log_x) {
    if (!varies(key)) return;
    report::PlotSpec plot{title, axis, y_label, log_x, false};
    report::Series pts{"runs", {}, {}, report::Series::Points, report::palette(0), 8};
    for (const RunSummary& s : runs) {
      const double v = value(s);
      if (!std::isfinite(v)) continue;
      pts.x.push_back(param(*s.run, key));
      pts.y.push_back(v);
    }
    if (pts.x.empty()) {
      notes.push_back(name.toStdString() + ": no run has the value (frames too sparse?)");
      return;
    }
    plot.series.push_back(pts);
    save(plot, name);
  };
  against("n", "N", "kappa_vs_N", "Substrate dissipation against size", "kappa, 0.05 <= strain <= 0.2",
          [](const RunSummary& s) { return s.kappa; }, true);
  against("n", "N", "theta_vs_N", "Crossover fit: effective diffusivity against size", "Theta",
          [](const RunSummary& s) { return s.theta; }, true);
  against("n", "N", "eta_c_vs_N", "Crossover fit: crossover strain against size", "eta_c",
          [](const RunSummary& s) { return s.eta_c; }, true);
  against("mu-g", "mu_g", "theta_vs_mu_g", "Crossover fit: effective diffusivity against grain friction", "Theta",
          [](const RunSummary& s) { return s.theta; }, false);
  against("mu-g", "mu_g", "eta_c_vs_mu_g", "Crossover fit: crossover strain against grain friction", "eta_c",
          [](const RunSummary& s) { return s.eta_c; }, false);
  against("n", "N", "shear_width_vs_N", "Shear-line width against size", "width [D]",
          [](const RunSummary& s) { return s.shear_width_D; }, true);
  for (const char* key : {"kn", "mu-g"}) {
    const QString axis = QString(key) == "kn" ? "k_n [N/m]" : "mu_g", tag = QString(key) == "kn" ? "kn" : "mu_g";
    against(key, axis, "yield_strain_vs_" + tag, "Yield strain (largest stress up to strain 0.05)", "yield strain",
            [](const RunSummary& s) { return s.yield_strain; }, QString(key) == "kn");
    against(key, axis, "yield_stress_vs_" + tag, "Yield stress (largest stress up to strain 0.05)",
            "yield stress [m g mu / D]", [](const RunSummary& s) { return s.yield_stress; }, QString(key) == "kn");
  }
  if (!quiet) {
    std::cerr << "campaign report of " << runs.size() << " runs in '" << out << "/': runs.csv, flow_stress_fit.csv, "
              << "stress_strain_over_seeds.csv";
    for (const QString& w : written) std::cerr << ", " << w.toStdString();
    std::cerr << "\n";
    for (const std::string& n : notes) std::cerr << "note: " << n << "\n";
  }
  return 0;
}

}  // namespace cli
