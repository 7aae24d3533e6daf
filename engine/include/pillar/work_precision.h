// The work-precision table: what the approximate levers (a larger dt, the bar speed-up S) cost
// in accuracy, as bench_work_precision measured them against replicas of the study's settings
// (docs/benchmarks.md, "Work against precision"). The app, the CLI and campaigns take their
// fastest setting within the noise floor from it. Its format and versions: docs/file-formats.md.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace pillar {

struct WorkPrecisionRow {
  double dt_s = 0, speedup = 1, wall_s = 0, wall_over_reference = 1;
  bool stable = true;
  bool replica = false;  // a replica of the reference (the study's dt and S), not a setting
  // Relative errors of the four statistics (NaN for an unstable run), the largest of them, and
  // the largest multiple of a statistic's noise floor.
  double curve_err = 0, flow_err = 0, shape_err = 0, d2min_err = 0;
  double largest_err = 0, largest_x_noise = 0;
  int draws = 1;                // runs of this setting (from different replicas' packings)
  bool errors_of_mean = false;  // the errors of the draws' mean statistics, or else the worst draw's
};

// The format: version 1 has no draws or draw_rule column (one run per row), version 2 adds draws
// (the worst draw's errors), version 3 adds draw_rule. Version 3 on, a first line names it.
inline constexpr int kWorkPrecisionFormat = 3;
inline constexpr const char* kWorkPrecisionVersionLine = "# pillarlab-work-precision format 3";
inline constexpr const char* kWorkPrecisionHeader =
    "dt_s,speedup,wall_s,wall_over_reference,stable,curve_err,curve_x_noise,flow_err,flow_x_noise,"
    "shape_err,shape_x_noise,d2min_err,d2min_x_noise,largest_err,largest_x_noise,kind,draws,draw_rule";

class WorkPrecisionTable {
 public:
  // A table of any format version up to kWorkPrecisionFormat. A newer version, a line that is
  // not a row of its header, or text that is no such table give an empty table.
  static WorkPrecisionTable parse(const std::string& csv_text);
  static const WorkPrecisionTable& builtin();  // resources/work_precision.csv, compiled in

  bool empty() const { return rows_.empty(); }
  const std::vector<WorkPrecisionRow>& rows() const { return rows_; }
  // The fastest stable setting with every statistic within `multiple` times its noise floor.
  std::optional<WorkPrecisionRow> fastest_within_noise(double multiple = 1.0) const;
  // The fastest stable setting whose largest relative error is at most `fraction`.
  std::optional<WorkPrecisionRow> fastest_within(double fraction) const;
  // The next tier when no setting is within the floor: within 2 x of it, the cheap settings'
  // worst runs missed the mean D2min by up to about 10 % and the flow stress by up to 3 %, at
  // under 1 % of the reference's time, which is what an interactive default needs
  // (bench_work_precision --draw-rule worst re-measures it).
  static constexpr double kNearNoiseMultiple = 2.0;
  // The default: the fastest within the noise floor, or if none is, the fastest within
  // kNearNoiseMultiple x the floor, or 2 %, or else 5 %; `why` says which.
  std::optional<WorkPrecisionRow> default_setting(std::string* why = nullptr) const;
  // The measured setting nearest to (dt, S) (log-log distance); `exact` when it is that one.
  struct Estimate {
    WorkPrecisionRow row;
    bool exact = false;
  };
  std::optional<Estimate> estimate(double dt_s, double speedup) const;

 private:
  std::vector<WorkPrecisionRow> rows_;
};

}  // namespace pillar
