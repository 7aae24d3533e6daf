// What the approximate levers cost in accuracy, as bench_work_precision measured it on the
// N = 1000 pillar (resources/work_precision.csv, built in): the GUI's default time step and bar
// speed-up are its fastest setting within the noise floor (or within 2 x of it, or 2 %, or 5 %,
// when no setting is within the floor), and the parameter panel shows the estimated error of the
// settings typed.
#pragma once
#include <QString>
#include <optional>
#include <vector>

namespace sim {

struct WorkPrecisionRow {
  double dt_s = 0, speedup = 1, wall_over_reference = 1;
  double largest_err = 0;      // the largest relative error of the four statistics
  double largest_x_noise = 0;  // the same as a multiple of each statistic's noise floor
  bool stable = true, replica = false;
  int draws = 1;  // runs of this setting from different replicas' packings
  // How the draws made the errors: those of their mean, or the worst draw's (format versions in
  // work_precision_format.h).
  bool errors_of_mean = false;
};

class WorkPrecisionTable {
 public:
  // Parses bench_work_precision's CSV of any format version up to work_precision_format::kVersion;
  // a newer version, or rows it cannot read, make the table empty.
  static WorkPrecisionTable parse(const QString& csv_text);
  static const WorkPrecisionTable& builtin();  // :/data/work_precision.csv

  bool empty() const { return rows_.empty(); }
  const std::vector<WorkPrecisionRow>& rows() const { return rows_; }
  // The fastest stable setting with every statistic within `multiple` times its noise floor.
  std::optional<WorkPrecisionRow> fastest_within_noise(double multiple = 1.0) const;
  // The next tier when no setting is within the floor: within 2 x of it, the cheap settings'
  // worst runs missed the mean D2min by up to about 10 % and the flow stress by up to 3 %, at
  // under 1 % of the reference's time, which is what an interactive default needs
  // (bench_work_precision --draw-rule worst re-measures it).
  static constexpr double kNearNoiseMultiple = 2.0;
  // The fastest stable setting whose largest relative error is at most `fraction`.
  std::optional<WorkPrecisionRow> fastest_within(double fraction) const;
  // The app's default: the fastest within the noise floor, or if none is, the fastest within
  // kNearNoiseMultiple x the floor, or 2 %, or else 5 %; `why` says which.
  std::optional<WorkPrecisionRow> default_setting(QString* why = nullptr) const;
  // The measured setting nearest to (dt, S) (log-log distance); `exact` when it is that one.
  struct Estimate {
    WorkPrecisionRow row;
    bool exact = false;
  };
  std::optional<Estimate> estimate(double dt_s, double speedup) const;
  // One line for the parameter panel.
  QString describe(double dt_s, double speedup) const;
  // For the quasistatic warning, which the app's own default sets off: the error measured at
  // exactly these settings, or empty when they were not measured (or are the reference).
  QString measured_note(double dt_s, double speedup) const;

 private:
  std::vector<WorkPrecisionRow> rows_;
};

}  // namespace sim
