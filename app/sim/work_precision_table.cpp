#include "work_precision_table.h"

namespace sim {

WorkPrecisionTable WorkPrecisionTable::parse(const QString& csv_text) {
  return WorkPrecisionTable(pillar::WorkPrecisionTable::parse(csv_text.toStdString()));
}

const WorkPrecisionTable& WorkPrecisionTable::builtin() {
  static const WorkPrecisionTable table(pillar::WorkPrecisionTable::builtin());
  return table;
}

std::optional<WorkPrecisionRow> WorkPrecisionTable::default_setting(QString* why) const {
  std::string reason;
  auto best = table_.default_setting(&reason);
  if (why) *why = QString::fromStdString(reason);
  return best;
}

QString WorkPrecisionTable::describe(double dt_s, double speedup) const {
  const auto e = table_.estimate(dt_s, speedup);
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
  const auto e = table_.estimate(dt_s, speedup);
  if (!e || !e->exact || e->row.replica || !e->row.stable || !(e->row.largest_err <= 1.0)) return {};
  return QString("measured at these settings: %1 % error at worst, %2 x the noise floor (Parameters panel)")
      .arg(100 * e->row.largest_err, 0, 'g', 2)
      .arg(e->row.largest_x_noise, 0, 'g', 2);
}

}  // namespace sim
