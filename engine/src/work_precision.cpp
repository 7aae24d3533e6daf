#include "pillar/work_precision.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "work_precision_csv.h"  // generated from resources/work_precision.csv

namespace pillar {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

// The version a "# pillarlab-work-precision format N" line names; 0 for any other line; -1 for
// an unreadable N.
int version_in(const std::string& line) {
  const std::string prefix = "# pillarlab-work-precision format ";
  if (line.rfind(prefix, 0) != 0) return 0;
  const std::string rest = line.substr(prefix.size());
  if (rest.empty() || rest.size() > 3 || rest.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::atoi(rest.c_str());
}

bool number(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

// The fastest stable setting (not a replica) that `good` accepts.
template <class Accept>
std::optional<WorkPrecisionRow> fastest_where(const std::vector<WorkPrecisionRow>& rows, Accept good) {
  std::optional<WorkPrecisionRow> best;
  for (const WorkPrecisionRow& r : rows) {
    if (r.replica || !r.stable || !good(r)) continue;
    if (!best || r.wall_over_reference < best->wall_over_reference) best = r;
  }
  return best;
}

}  // namespace

WorkPrecisionTable WorkPrecisionTable::parse(const std::string& csv_text) {
  std::vector<std::string> lines;
  {
    std::stringstream in(csv_text);
    for (std::string line; std::getline(in, line);)
      if (!trimmed(line).empty()) lines.push_back(trimmed(line));
  }
  if (lines.empty()) return {};
  // The version line (format 3 on), else the version the header's columns imply.
  int version = version_in(lines.front());
  if (version < 0 || version > kWorkPrecisionFormat) return {};
  if (version > 0) lines.erase(lines.begin());
  if (lines.empty() || lines.front().rfind("dt_s,speedup,wall_s,", 0) != 0) return {};
  const std::vector<std::string> header = split(lines.front());
  auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : int(it - header.begin());
  };
  if (version == 0) version = column("draw_rule") >= 0 ? 3 : column("draws") >= 0 ? 2 : 1;
  const int dt = column("dt_s"), s = column("speedup"), wall = column("wall_s"),
            ratio = column("wall_over_reference"), stable = column("stable"), curve = column("curve_err"),
            flow = column("flow_err"), shape = column("shape_err"), d2min = column("d2min_err"),
            err = column("largest_err"), noise = column("largest_x_noise"), kind = column("kind");
  const int draws = version >= 2 ? column("draws") : -1, rule = version >= 3 ? column("draw_rule") : -1;
  if (std::min({dt, s, wall, ratio, stable, err, noise, kind}) < 0) return {};
  if ((version >= 2 && draws < 0) || (version >= 3 && rule < 0)) return {};
  WorkPrecisionTable t;
  for (size_t k = 1; k < lines.size(); ++k) {
    if (lines[k][0] == '#') continue;
    const std::vector<std::string> f = split(lines[k]);
    if (f.size() != header.size()) return {};
    WorkPrecisionRow r;
    double stable_flag = 0;
    if (!number(f[dt], r.dt_s) || !number(f[s], r.speedup) || !number(f[wall], r.wall_s) ||
        !number(f[ratio], r.wall_over_reference) || !number(f[stable], stable_flag))
      return {};
    r.stable = stable_flag == 1;
    // Errors are "nan" for a run the watchdog stopped.
    auto error = [&](int c) { return c < 0 ? NAN : std::strtod(f[c].c_str(), nullptr); };
    r.curve_err = error(curve);
    r.flow_err = error(flow);
    r.shape_err = error(shape);
    r.d2min_err = error(d2min);
    r.largest_err = error(err);
    r.largest_x_noise = error(noise);
    r.replica = f[kind] == "replica";
    // Version 1: one run per row; version 2: the worst of its draws; version 3: as it says.
    if (version >= 2) r.draws = std::max(1, std::atoi(f[draws].c_str()));
    r.errors_of_mean = version >= 3 && f[rule] == "mean";
    t.rows_.push_back(r);
  }
  return t;
}

const WorkPrecisionTable& WorkPrecisionTable::builtin() {
  static const WorkPrecisionTable table = parse(generated::kWorkPrecisionCsv);
  return table;
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::fastest_within_noise(double multiple) const {
  return fastest_where(rows_, [&](const WorkPrecisionRow& r) { return r.largest_x_noise <= multiple; });
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::fastest_within(double fraction) const {
  return fastest_where(rows_, [&](const WorkPrecisionRow& r) { return r.largest_err <= fraction; });
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::default_setting(std::string* why) const {
  if (auto best = fastest_within_noise()) {
    if (why) *why = "the fastest setting within the noise floor of the study's own settings";
    return best;
  }
  if (auto best = fastest_within_noise(kNearNoiseMultiple)) {
    if (why) *why = "no setting was within the noise floor; the fastest within 2 x of it";
    return best;
  }
  for (double fraction : {0.02, 0.05}) {
    if (auto best = fastest_within(fraction)) {
      if (why) *why = std::string("no setting was within the noise floor; the fastest within ") +
                      (fraction == 0.02 ? "2 %" : "5 %");
      return best;
    }
  }
  if (why) *why = "no measured setting is within 5 %";
  return std::nullopt;
}

std::optional<WorkPrecisionTable::Estimate> WorkPrecisionTable::estimate(double dt_s, double speedup) const {
  std::optional<Estimate> best;
  double best_distance = INFINITY;
  for (const WorkPrecisionRow& r : rows_) {
    const double a = std::log(dt_s / r.dt_s), b = std::log(speedup / r.speedup);
    const double d = a * a + b * b;
    if (d < best_distance) {
      best_distance = d;
      best = Estimate{r, d < 1e-6};
    }
  }
  return best;
}

}  // namespace pillar
