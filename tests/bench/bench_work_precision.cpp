// bench_work_precision: run time against error for the two approximate levers of docs/model.md §5, a
// larger time step dt and the bar speed-up S, on the N = 1000 pillar (sleeping on: it is exact).
//
// The reference is the study's dt and v_c (S = 1). The dynamics are chaotic, so runs are
// compared by statistics, and the noise floor of each statistic is what replicas of the
// reference whose grains start 1e-9 D apart give: each replica against the mean of the others,
// the largest of them. Every (dt, S) of the sweep runs once and is compared with the mean of
// the replicas. Statistics (relative errors):
//   curve   RMS over 20 strain bins of the difference of the binned stress-strain curves,
//           over the reference's flow stress;
//   flow    the mean stress over the last three quarters of the strain;
//   shape   RMS difference of the left and right edges of the pillar at the end, per slab of
//           one D, over W0;
//   d2min   the mean D2min over four windows of (8/15) R/v_c in the second half.
// Writes <out>.csv (header dt_s,speedup,wall_s,...; one row per replica and per setting),
// <out>.png and .pdf (run time against the largest relative error), and names on stdout the
// fastest settings within the noise floor (every statistic within its floor) and within 2 %.
// Usage: bench_work_precision [--strain 0.2] [--replicas 3] [--dt 1e-5,2e-5,...] [--speedup 1,10,100,1000]
//                             [--n 1000] [--packings DIR] [--out work_precision] [--threads 0] [--jobs 1]
// --replot FILE.csv: no runs; the table, summary and plot again from an earlier run's CSV (with
// --n and --strain for the title), e.g. after a change to the plot.
// --jobs J: J runs at a time, each on its own thread (then --threads 1 is the sensible choice);
// the longest runs start first. Wall times are then those of runs sharing the machine J ways.
// --cache DIR (default <out>_runs): every run's statistics are kept there, one file per run, and
// a run whose file is there is not made again. So new settings can be swept later against the same
// replicas. Delete the directory after a change to the model or to the statistics.
// --draws K: a setting that costs at most a fifth of the reference (dt S >= 5 dt_study) runs K
// times, from the packings of replicas 0 .. K-1, and its row gives their mean wall time.
// --draw-rule mean|worst: how the draws make the row's errors. mean (the default): the errors of the draws' mean statistics (curve bin by bin, edges slab by slab), the
// setting's own statistics with the scatter of one run averaged down. worst: for each statistic
// the largest error of any draw, so a row is within the floor only if every draw is. A setting no different from the reference would rarely pass that: the floor is the
// largest of the replicas' errors, and the worst of K draws in four statistics at once lies
// above it more often than not. The run prints this for both rules, measured on the replicas
// themselves ("the rule on the reference itself"); a single draw lands on either side of the
// floor by chance.
#include <QApplication>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "bench_common.h"
#include "plot_figure.h"
#include "protocol_result_file.h"
#include "protocol_run.h"
#include "pillar/work_precision.h"

namespace {

struct Errors {
  double curve = NAN, flow = NAN, shape = NAN, d2min = NAN;
  double largest() const { return std::max({curve, flow, shape, d2min}); }
};

// The mean of several results: the reference a run is compared with.
struct Reference {
  std::vector<double> stress_bins;
  double flow_stress = 0, mean_d2min_R2 = 0;
  std::vector<double> left, right;  // per slab, W0
};

Reference mean_of(const std::vector<const bench::ProtocolResult*>& runs) {
  Reference ref;
  const size_t bins = runs.front()->stress_bins.size();
  size_t slabs = runs.front()->boundary.left_over_W0.size();
  for (const auto* r : runs) slabs = std::min(slabs, r->boundary.left_over_W0.size());
  ref.stress_bins.assign(bins, 0.0);
  ref.left.assign(slabs, 0.0);
  ref.right.assign(slabs, 0.0);
  const double k = 1.0 / double(runs.size());
  for (const auto* r : runs) {
    for (size_t b = 0; b < bins; ++b) ref.stress_bins[b] += k * r->stress_bins[b];
    for (size_t s = 0; s < slabs; ++s) {
      ref.left[s] += k * r->boundary.left_over_W0[s];
      ref.right[s] += k * r->boundary.right_over_W0[s];
    }
    ref.flow_stress += k * r->flow_stress;
    ref.mean_d2min_R2 += k * r->mean_d2min_R2;
  }
  return ref;
}

// The errors of a run, or of the mean of several (a Reference too), against a reference.
Errors errors(const Reference& run, const Reference& ref) {
  Errors e;
  double sum = 0;
  int count = 0;
  for (size_t b = 0; b < ref.stress_bins.size() && b < run.stress_bins.size(); ++b) {
    if (!std::isfinite(run.stress_bins[b]) || !std::isfinite(ref.stress_bins[b])) continue;
    const double d = run.stress_bins[b] - ref.stress_bins[b];
    sum += d * d;
    ++count;
  }
  e.curve = count > 0 ? std::sqrt(sum / count) / ref.flow_stress : NAN;
  e.flow = std::abs(run.flow_stress - ref.flow_stress) / ref.flow_stress;
  sum = 0;
  count = 0;
  for (size_t s = 0; s < ref.left.size() && s < run.left.size(); ++s) {
    const double dl = run.left[s] - ref.left[s], dr = run.right[s] - ref.right[s];
    sum += 0.5 * (dl * dl + dr * dr);
    ++count;
  }
  e.shape = count > 0 ? std::sqrt(sum / count) : NAN;
  e.d2min = std::abs(run.mean_d2min_R2 - ref.mean_d2min_R2) / ref.mean_d2min_R2;
  return e;
}

Errors errors(const bench::ProtocolResult& run, const Reference& ref) {
  return run.stable ? errors(mean_of({&run}), ref) : Errors{};
}

Errors largest_of(const Errors& a, const Errors& b) {
  return {std::max(a.curve, b.curve), std::max(a.flow, b.flow), std::max(a.shape, b.shape), std::max(a.d2min, b.d2min)};
}

// How a setting's K draws make its row: the error of their mean (the setting's own statistics,
// with the scatter of one run averaged down), or the largest error of any one draw.
enum class DrawRule { Mean, Worst };

Errors setting_errors(const std::vector<const bench::ProtocolResult*>& draws, const Reference& ref, DrawRule rule) {
  if (rule == DrawRule::Mean) return errors(mean_of(draws), ref);
  Errors worst{0, 0, 0, 0};
  for (const auto* run : draws) worst = largest_of(worst, errors(*run, ref));
  return worst;
}

// Each replica's errors against the mean of the others.
std::vector<Errors> leave_one_out(const std::vector<const bench::ProtocolResult*>& replicas) {
  std::vector<Errors> out;
  for (const auto* r : replicas) {
    std::vector<const bench::ProtocolResult*> others;
    for (const auto* o : replicas)
      if (o != r) others.push_back(o);
    out.push_back(errors(*r, mean_of(others)));
  }
  return out;
}

// The noise floor of each statistic: the largest leave-one-out error of the replicas.
Errors floor_of(const std::vector<const bench::ProtocolResult*>& replicas) {
  Errors floor{0, 0, 0, 0};
  for (const Errors& e : leave_one_out(replicas)) floor = largest_of(floor, e);
  return floor;
}

// How strict "within the floor" is, measured on the reference itself. Each set of k replicas
// plays a setting of k draws (its row made by `rule`), and the other replicas play the
// reference: their mean, and their floor. Prints, over all such sets, how many are within that
// floor in each statistic and in all four: a setting no different from the reference passes
// about that often.
void print_self_test(const std::vector<bench::ProtocolResult>& reps, int k, DrawRule rule) {
  const int r_count = int(reps.size());
  if (k < 1 || r_count - k < 3) return;
  int sets = 0, all_four = 0;
  int within[4] = {0, 0, 0, 0};
  std::vector<int> pick(static_cast<size_t>(k));
  std::iota(pick.begin(), pick.end(), 0);
  while (true) {
    std::vector<const bench::ProtocolResult*> picked, rest;
    for (int q = 0; q < r_count; ++q)
      (std::find(pick.begin(), pick.end(), q) == pick.end() ? rest : picked).push_back(&reps[size_t(q)]);
    const Errors floor = floor_of(rest), e = setting_errors(picked, mean_of(rest), rule);
    const bool in[4] = {e.curve <= floor.curve, e.flow <= floor.flow, e.shape <= floor.shape, e.d2min <= floor.d2min};
    for (int s = 0; s < 4; ++s) within[s] += in[s];
    all_four += in[0] && in[1] && in[2] && in[3];
    ++sets;
    int at = k - 1;  // the next set of k in lexicographic order
    while (at >= 0 && pick[size_t(at)] == r_count - k + at) --at;
    if (at < 0) break;
    ++pick[size_t(at)];
    for (int c = at + 1; c < k; ++c) pick[size_t(c)] = pick[size_t(c - 1)] + 1;
  }
  const auto percent = [&](int count) { return std::to_string(int(std::lround(100.0 * count / sets))) + " %"; };
  std::cout << "# the rule on the reference itself: " << k << " replica(s) as the draws ("
            << (rule == DrawRule::Mean ? "their mean" : "the worst of them") << ") against the other " << r_count - k
            << ": within the floor in all four statistics in " << all_four << " of " << sets << " sets ("
            << percent(all_four) << "); curve " << percent(within[0]) << ", flow " << percent(within[1])
            << ", shape " << percent(within[2]) << ", d2min " << percent(within[3]) << "\n";
}

// Runs tasks[k]() for every k on `jobs` threads, in the order given, and waits for all.
void run_all(const std::vector<std::function<void()>>& tasks, int jobs) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t k = next++; k < tasks.size(); k = next++) tasks[k]();
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

struct Row {
  double dt_s, speedup, wall_s;
  bool stable;
  Errors err;
  bool replica;
  int draws = 1;
  DrawRule rule = DrawRule::Mean;  // how the draws made the errors
};

// The CSV (also on stdout), the fastest settings and the plot, from the rows of every run. The
// noise floor of a statistic is the largest leave-one-out error of the replicas.
int write_outputs(const std::vector<Row>& rows, int n, double strain, const std::string& out) {
  Errors floor;
  double reference_wall = 0;
  int replicas = 0;
  for (const Row& r : rows) {
    if (!r.replica) continue;
    auto keep_largest = [](double& f, double v) { f = std::isnan(f) ? v : std::max(f, v); };
    keep_largest(floor.curve, r.err.curve);
    keep_largest(floor.flow, r.err.flow);
    keep_largest(floor.shape, r.err.shape);
    keep_largest(floor.d2min, r.err.d2min);
    reference_wall += r.wall_s;
    ++replicas;
  }
  reference_wall /= std::max(1, replicas);
  std::vector<double> speedups;
  for (const Row& r : rows)
    if (!r.replica && std::find(speedups.begin(), speedups.end(), r.speedup) == speedups.end())
      speedups.push_back(r.speedup);
  const auto x_noise = [&](double v, double f) { return f > 0 ? v / f : NAN; };
  const auto worst_x = [&](const Errors& e) {  // the largest multiple of a statistic's floor
    return std::max({x_noise(e.curve, floor.curve), x_noise(e.flow, floor.flow), x_noise(e.shape, floor.shape),
                     x_noise(e.d2min, floor.d2min)});
  };
  std::ofstream csv(out + ".csv");
  const std::string header = std::string(pillar::kWorkPrecisionVersionLine) + "\n" + pillar::kWorkPrecisionHeader + "\n";
  csv << header;
  std::cout << header;
  const Row* fastest_floor = nullptr;
  const Row* fastest_2pc = nullptr;
  const Row* fastest_2x = nullptr;  // the app's fallback when no setting is within the floor
  for (const Row& r : rows) {
    const Errors& e = r.err;
    const double worst = worst_x(e);
    char line[512];
    std::snprintf(line, sizeof line, "%.4g,%g,%.4g,%.4g,%d,%.4g,%.3g,%.4g,%.3g,%.4g,%.3g,%.4g,%.3g,%.4g,%.3g,%s,%d,%s\n",
                  r.dt_s, r.speedup, r.wall_s, r.wall_s / reference_wall, r.stable ? 1 : 0, e.curve,
                  x_noise(e.curve, floor.curve), e.flow, x_noise(e.flow, floor.flow), e.shape,
                  x_noise(e.shape, floor.shape), e.d2min, x_noise(e.d2min, floor.d2min), e.largest(), worst,
                  r.replica ? "replica" : "sweep", r.draws, r.rule == DrawRule::Mean ? "mean" : "worst");
    csv << line;
    std::cout << line;
    if (r.replica || !r.stable) continue;
    if (worst <= 1.0 && (!fastest_floor || r.wall_s < fastest_floor->wall_s)) fastest_floor = &r;
    if (worst <= 2.0 && (!fastest_2x || r.wall_s < fastest_2x->wall_s)) fastest_2x = &r;
    if (e.largest() <= 0.02 && (!fastest_2pc || r.wall_s < fastest_2pc->wall_s)) fastest_2pc = &r;
  }
  // A setting in a word (the plot's notes), and with its share of the reference's time (stdout).
  auto brief = [&](const Row* r) {
    if (!r) return std::string("none of the settings");
    const std::string draws_text =
        r->draws > 1 ? std::string(r->rule == DrawRule::Mean ? ", the mean of " : ", the worst of ") +
                           std::to_string(r->draws) + " draws"
                     : std::string();
    char text[160];
    std::snprintf(text, sizeof text, "dt = %g s, S = %g (%.1f s%s)", r->dt_s, r->speedup, r->wall_s, draws_text.c_str());
    return std::string(text);
  };
  auto describe = [&](const Row* r) {
    if (!r) return brief(r);
    char text[80];
    std::snprintf(text, sizeof text, ", %.4f of the reference's %.1f s", r->wall_s / reference_wall, reference_wall);
    return brief(r) + text;
  };
  std::cout << "# noise floor (relative): curve " << floor.curve << ", flow " << floor.flow << ", shape "
            << floor.shape << ", d2min " << floor.d2min << "\n";
  std::cout << "# fastest within the noise floor: " << describe(fastest_floor) << "\n";
  std::cout << "# fastest within 2 x the noise floor: " << describe(fastest_2x) << "\n";
  std::cout << "# fastest within 2 %: " << describe(fastest_2pc) << "\n";

  // The error axis is the largest multiple of a statistic's noise floor, the figure the choice
  // of settings rests on (the relative errors are in the table): the replicas lie at or below 1.
  report::PlotSpec plot("Work-precision, N = " + QString::number(n) + ", strain 0 to " + QString::number(strain),
                        "wall time [s]", "largest error / its noise floor", true, true);
  // Okabe-Ito without its black (the replicas' colour), and two more, so that nine speed-ups
  // each have their own colour.
  const QColor colours[] = {QColor(0, 114, 178),  QColor(213, 94, 0),   QColor(0, 158, 115),
                            QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233),
                            QColor(200, 190, 40),  QColor(136, 34, 85), QColor(120, 120, 120)};
  for (size_t k = 0; k < speedups.size(); ++k) {
    std::vector<double> x, y;
    for (const Row& r : rows)
      if (!r.replica && r.stable && r.speedup == speedups[k] && worst_x(r.err) > 0) {
        x.push_back(r.wall_s);
        y.push_back(worst_x(r.err));
      }
    const QColor colour = colours[k % 9];
    plot.series.emplace_back("S = " + QString::number(speedups[k]) + " (dt up the line)", x, y,
                             report::Series::Line, colour, 1.5);
    plot.series.emplace_back("", x, y, report::Series::Points, colour, 7);
  }
  std::vector<double> rx, ry;
  for (const Row& r : rows)
    if (r.replica) {
      rx.push_back(r.wall_s);
      ry.push_back(worst_x(r.err));
    }
  plot.series.emplace_back("replicas of the reference (noise)", rx, ry, report::Series::Points, QColor(0, 0, 0), 9);
  double lo = 1e30, hi = 0;  // the floor's line across the runs that finished
  for (const Row& r : rows) {
    if (!r.stable) continue;
    lo = std::min(lo, r.wall_s);
    hi = std::max(hi, r.wall_s);
  }
  plot.series.emplace_back("the noise floor", std::vector<double>{lo, hi}, std::vector<double>{1.0, 1.0},
                           report::Series::Line, QColor(0, 0, 0), 1.0);
  // The runs fill the plot on both sides of the floor: the legend goes under it.
  plot.legend_below = true;
  plot.legend_columns = 3;
  plot.notes << QString::fromStdString("fastest within the noise floor: " + brief(fastest_floor))
             << QString::fromStdString("fastest within 2 x the noise floor: " + brief(fastest_2x))
             << QString::fromStdString("fastest within 2 %: " + brief(fastest_2pc));
  QString error;
  if (!report::save_plot(plot, QString::fromStdString(out), &error)) {
    std::cerr << "cannot write the plot: " << error.toStdString() << "\n";
    return 1;
  }
  std::cerr << "wrote " << out << ".csv, " << out << ".png and " << out << ".pdf\n";
  return 0;
}

// --replot FILE.csv: the rows of an earlier run's table, to redraw its plot without the runs.
std::vector<Row> read_rows(const std::string& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<Row> rows;
  const pillar::WorkPrecisionTable table = pillar::WorkPrecisionTable::parse(text.str());
  for (const pillar::WorkPrecisionRow& r : table.rows())
    rows.push_back({r.dt_s, r.speedup, r.wall_s, r.stable, Errors{r.curve_err, r.flow_err, r.shape_err, r.d2min_err},
                    r.replica, r.draws, r.errors_of_mean ? DrawRule::Mean : DrawRule::Worst});
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);  // the plot is drawn with QCustomPlot
  bench::check_options(argc, argv, {"--strain", "--replicas", "--dt", "--speedup", "--n", "--packings", "--out", "--threads",
                                    "--jobs", "--replot", "--cache", "--draws", "--draw-rule"});
  int n = 1000, replicas = 3, threads = 0, jobs = 1, draws = 1;
  double strain = 0.2;
  std::string dir = "bench-packings", out = "work_precision", replot, cache;
  DrawRule draw_rule = DrawRule::Mean;
  pillar::Params study;
  const double limit = study.dt_stability_limit_s();
  std::vector<double> dts;
  for (double dt = study.dt_s; dt <= 0.5 * limit; dt *= 2) dts.push_back(dt);
  dts.push_back(0.9 * limit);
  std::vector<double> speedups{1, 10, 100, 1000};
  for (int k = 1; k + 1 < argc; k += 2) {
    const char* key = argv[k];
    const char* value = argv[k + 1];
    if (!std::strcmp(key, "--strain")) strain = std::atof(value);
    else if (!std::strcmp(key, "--replicas")) replicas = std::max(2, std::atoi(value));
    else if (!std::strcmp(key, "--dt")) dts = bench::double_list(value);
    else if (!std::strcmp(key, "--speedup")) speedups = bench::double_list(value);
    else if (!std::strcmp(key, "--n")) n = std::atoi(value);
    else if (!std::strcmp(key, "--packings")) dir = value;
    else if (!std::strcmp(key, "--out")) out = value;
    else if (!std::strcmp(key, "--threads")) threads = std::atoi(value);
    else if (!std::strcmp(key, "--jobs")) jobs = std::max(1, std::atoi(value));
    else if (!std::strcmp(key, "--replot")) replot = value;
    else if (!std::strcmp(key, "--cache")) cache = value;
    else if (!std::strcmp(key, "--draws")) draws = std::max(1, std::atoi(value));
    else if (!std::strcmp(key, "--draw-rule")) {
      if (!std::strcmp(value, "mean")) draw_rule = DrawRule::Mean;
      else if (!std::strcmp(value, "worst")) draw_rule = DrawRule::Worst;
      else {
        std::cerr << "--draw-rule takes mean or worst, not '" << value << "'\n";
        return 2;
      }
    }
  }
  if (!replot.empty()) {
    const std::vector<Row> rows = read_rows(replot);
    if (rows.empty()) {
      std::cerr << "'" << replot << "' is not a table of bench_work_precision (header dt_s,speedup,wall_s,...)\n";
      return 2;
    }
    return write_outputs(rows, n, strain, out);
  }
  const pillar::Packing packing = bench::cached_packing(n, 1, dir);
  study.n_grains = n;
  const int bins = 20;
  if (cache.empty()) cache = out + "_runs";
  std::error_code made;
  std::filesystem::create_directories(cache, made);
  if (made) {
    std::cerr << "cannot make the directory '" << cache << "' for the runs' results: " << made.message() << "\n";
    return 2;
  }
  std::cerr << "reference: " << replicas << " replicas at dt = " << study.dt_s << " s, S = 1, to strain " << strain
            << "; results kept in " << cache << "/\n";
  // One run: from the cache if it is there, else made and saved. Each writes its own slot.
  std::mutex log;
  auto run_or_load = [&](const pillar::Params& p, int draw, bench::ProtocolResult* result, const std::string& what) {
    const std::string file = bench::result_file_name(cache, n, strain, p.dt_s, p.bar_speedup, draw);
    const bool cached = bench::load_result(file, result);
    if (!cached) {
      *result = bench::run_protocol(p, bench::perturbed(packing, draw, study.diameter_large_m), strain, bins, threads);
      bench::save_result(*result, file);
    }
    std::lock_guard<std::mutex> lock(log);
    std::cerr << "  " << what << ": " << result->wall_s << " s" << (cached ? " (cached)" : "");
    if (result->stable) std::cerr << ", flow stress " << result->flow_stress << " m g mu / D\n";
    else std::cerr << "  (stopped: " << result->failure << ")\n";
  };
  std::vector<bench::ProtocolResult> reps(replicas);
  std::vector<std::function<void()>> tasks;
  for (int r = 0; r < replicas; ++r)
    tasks.push_back([&, r] { run_or_load(study, r, &reps[r], "replica " + std::to_string(r)); });
  struct Setting {
    double dt_s, speedup;
    std::vector<bench::ProtocolResult> runs;  // one per draw
  };
  std::vector<Setting> sweep;
  for (double s : speedups)
    for (double dt : dts) {
      if (s == 1 && dt == study.dt_s) continue;  // not the reference itself
      const bool cheap = dt * s >= 5 * study.dt_s * (1 - 1e-9);
      sweep.push_back({dt, s, std::vector<bench::ProtocolResult>(size_t(cheap ? draws : 1))});
    }
  // Longest first (steps ~ 1 / (dt S)), so that the last runs to start are short.
  std::vector<size_t> order(sweep.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return sweep[a].dt_s * sweep[a].speedup < sweep[b].dt_s * sweep[b].speedup;
  });
  for (size_t k : order)
    for (size_t d = 0; d < sweep[k].runs.size(); ++d)
      tasks.push_back([&, k, d] {
        Setting& st = sweep[k];
        pillar::Params p = study;
        p.dt_s = st.dt_s;
        p.bar_speedup = st.speedup;
        std::ostringstream what;
        what << "dt = " << st.dt_s << " s, S = " << st.speedup << ", draw " << d;
        run_or_load(p, int(d), &st.runs[d], what.str());
      });
  run_all(tasks, jobs);
  std::vector<const bench::ProtocolResult*> all;
  for (const auto& r : reps) all.push_back(&r);
  std::vector<Row> rows;
  const std::vector<Errors> replica_errors = leave_one_out(all);
  for (int r = 0; r < replicas; ++r) rows.push_back({study.dt_s, 1.0, reps[r].wall_s, true, replica_errors[r], true});
  const Reference ref = mean_of(all);
  for (const Setting& st : sweep) {  // the errors by the draw rule, the mean wall time
    Row row{st.dt_s, st.speedup, 0.0, true, Errors{}, false, int(st.runs.size()), draw_rule};
    std::vector<const bench::ProtocolResult*> runs;
    for (const bench::ProtocolResult& run : st.runs) {
      row.wall_s += run.wall_s / double(st.runs.size());
      row.stable = row.stable && run.stable;
      runs.push_back(&run);
    }
    if (row.stable) row.err = setting_errors(runs, ref, draw_rule);
    rows.push_back(row);
  }
  const int status = write_outputs(rows, n, strain, out);
  print_self_test(reps, 1, DrawRule::Mean);  // one draw: its mean is its worst
  if (draws > 1)
    for (DrawRule rule : {DrawRule::Mean, DrawRule::Worst}) print_self_test(reps, draws, rule);
  return status;
}
