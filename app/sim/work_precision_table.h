// The work-precision table (pillar/work_precision.h) as the app shows it: the GUI's default time
// step and bar speed-up are its default setting, and the parameter panel and the status bar
// describe the estimated error of the settings typed.
#pragma once
#include <QString>
#include <optional>
#include <vector>

#include "pillar/work_precision.h"

namespace sim {

using WorkPrecisionRow = pillar::WorkPrecisionRow;

class WorkPrecisionTable {
 public:
  static WorkPrecisionTable parse(const QString& csv_text);
  static const WorkPrecisionTable& builtin();  // compiled in from resources/work_precision.csv

  bool empty() const { return table_.empty(); }
  const std::vector<WorkPrecisionRow>& rows() const { return table_.rows(); }
  std::optional<WorkPrecisionRow> fastest_within_noise(double multiple = 1.0) const {
    return table_.fastest_within_noise(multiple);
  }
  std::optional<WorkPrecisionRow> default_setting(QString* why = nullptr) const;
  std::optional<pillar::WorkPrecisionTable::Estimate> estimate(double dt_s, double speedup) const {
    return table_.estimate(dt_s, speedup);
  }
  // One line for the parameter panel.
  QString describe(double dt_s, double speedup) const;
  // For the quasistatic warning, which the app's own default sets off: the error measured at
  // exactly these settings, or empty when they were not measured (or are the reference).
  QString measured_note(double dt_s, double speedup) const;

 private:
  explicit WorkPrecisionTable(pillar::WorkPrecisionTable table) : table_(std::move(table)) {}
  pillar::WorkPrecisionTable table_;
};

}  // namespace sim
