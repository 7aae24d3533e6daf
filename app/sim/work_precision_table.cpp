#include "work_precision_table.h"

#include "work_precision_format.h"

#include <algorithm>

#include <QFile>
#include <QStringList>
#include <cmath>

// The table is compiled into the app's static library: register its resources (outside any
// namespace, as Q_INIT_RESOURCE requires; registering twice is harmless).
static void init_table_resources() { Q_INIT_RESOURCE(resources); }

namespace sim {

WorkPrecisionTable WorkPrecisionTable::parse(const QString& csv_text) {
  WorkPrecisionTable t;
  QStringList lines = csv_text.split('\n', Qt::SkipEmptyParts);
  if (lines.isEmpty()) return t;
  // The version line (format 3 on), else the version the header's columns imply.
  int version = work_precision_format::version_in(lines.front().trimmed().toStdString());
  if (version < 0 || version > work_precision_format::kVersion) return t;
  if (version > 0) lines.removeFirst();
  if (lines.isEmpty() || !lines.front().startsWith("dt_s,speedup,wall_s,")) return t;
  const QStringList header = lines.front().trimmed().split(',');
  if (version == 0) {
    std::vector<std::string> columns;
    for (const QString& c : header) columns.push_back(c.toStdString());
    version = work_precision_format::version_from_header(columns);
  }
  const int dt = header.indexOf("dt_s"), s = header.indexOf("speedup"), ratio = header.indexOf("wall_over_reference"),
            stable = header.indexOf("stable"), err = header.indexOf("largest_err"),
            noise = header.indexOf("largest_x_noise"), kind = header.indexOf("kind");
  const int draws = version >= 2 ? header.indexOf("draws") : -1;
  const int rule = version >= 3 ? header.indexOf("draw_rule") : -1;
  if (std::min({dt, s, ratio, stable, err, noise, kind}) < 0) return t;
  if ((version >= 2 && draws < 0) || (version >= 3 && rule < 0)) return t;
  for (int k = 1; k < lines.size(); ++k) {
    if (lines[k].startsWith('#')) continue;
    const QStringList f = lines[k].trimmed().split(',');
    if (f.size() != header.size()) return {};
    WorkPrecisionRow r;
    bool ok[4];
    r.dt_s = f[dt].toDouble(&ok[0]);
    r.speedup = f[s].toDouble(&ok[1]);
    r.wall_over_reference = f[ratio].toDouble(&ok[2]);
    r.stable = f[stable].toInt(&ok[3]) == 1;
    r.largest_err = f[err].toDouble();  // "nan" for a run the watchdog stopped
    r.largest_x_noise = f[noise].toDouble();
    r.replica = f[kind] == "replica";
    // Version 1: one run per row; version 2: the worst of its draws; version 3: as it says.
    if (version >= 2) r.draws = std::max(1, f[draws].toInt());
    r.errors_of_mean = version >= 3 && f[rule] == "mean";
    if (!(ok[0] && ok[1] && ok[2] && ok[3])) return {};
    t.rows_.push_back(r);
  }
  return t;
}

const WorkPrecisionTable& WorkPrecisionTable::builtin() {
  static const WorkPrecisionTable table = [] {
    init_table_resources();
    QFile f(":/data/work_precision.csv");
    return f.open(QIODevice::ReadOnly) ? parse(QString::fromUtf8(f.readAll())) : WorkPrecisionTable{};
  }();
  return table;
}

namespace {
// The fastest stable sweep row (not a replica) that `good` accepts.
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

std::optional<WorkPrecisionRow> WorkPrecisionTable::fastest_within_noise(double multiple) const {
  return fastest_where(rows_, [&](const WorkPrecisionRow& r) { return r.largest_x_noise <= multiple; });
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::fastest_within(double fraction) const {
  return fastest_where(rows_, [&](const WorkPrecisionRow& r) { return r.largest_err <= fraction; });
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::default_setting(QString* why) const {
  if (auto best = fastest_within_noise()) {
    if (why) *why = "the fastest setting within the noise floor of the study's own settings";
    return best;
  }
  if (auto best = fastest_within_noise(kNearNoiseMultiple)) {
    if (why) *why = QString("no setting was within the noise floor; the fastest within %1 x of it").arg(kNearNoiseMultiple);
    return best;
  }
  for (double fraction : {0.02, 0.05}) {
    if (auto best = fastest_within(fraction)) {
      if (why) *why = QString("no setting was within the noise floor; the fastest within %1 %").arg(100 * fraction);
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

QString WorkPrecisionTable::describe(double dt_s, double speedup) const {
  const auto e = estimate(dt_s, speedup);
  if (!e) return "no work-precision table: the error of dt and S is not known";
  const WorkPrecisionRow& r = e->row;
  const QString where = e->exact ? QString("at these settings")
                                 : QString("nearest measured: dt = %1 s, S = %2").arg(r.dt_s, 0, 'g', 3).arg(r.speedup);
  if (r.replica) return QString("the study's dt and bar speed: the reference itself (%1)").arg(where);
  if (!r.stable) return QString("estimated: unstable, the watchdog stopped this setting (%1)").arg(where);
  if (!(r.largest_err <= 1.0)) return QString("estimated: unusable, the measured error was above 100 % (%1)").arg(where);
  const QString draws = r.draws > 1 ? QString(r.errors_of_mean ? ", the mean of %1 runs" : ", the worst of %1 runs").arg(r.draws)
                                    : QString();
  return QString("estimated error against the study's dt and v_c: %1 % (%2 x the noise floor%5), run time x %3 (%4)")
      .arg(100 * r.largest_err, 0, 'g', 2)
      .arg(r.largest_x_noise, 0, 'g', 2)
      .arg(r.wall_over_reference, 0, 'g', 2)
      .arg(where)
      .arg(draws);
}

QString WorkPrecisionTable::measured_note(double dt_s, double speedup) const {
  const auto e = estimate(dt_s, speedup);
  if (!e || !e->exact || e->row.replica || !e->row.stable || !(e->row.largest_err <= 1.0)) return {};
  return QString("measured at these settings: %1 % error at worst, %2 x the noise floor (Parameters panel)")
      .arg(100 * e->row.largest_err, 0, 'g', 2)
      .arg(e->row.largest_x_noise, 0, 'g', 2);
}

}  // namespace sim
