// The work-precision table's format (docs/file-formats.md), shared by its writer
// (bench_work_precision), the app's reader and --replot. No Qt: the benchmark uses it too.
//   version 1: no draws or draw_rule column; each row is one run
//   version 2: draws (runs per setting); a row's errors are its worst run's
//   version 3: draws and draw_rule ("mean": the errors of the runs' mean statistics, or "worst")
#pragma once
#include <string>
#include <vector>

namespace work_precision_format {

inline constexpr int kVersion = 3;
inline constexpr const char* kVersionLinePrefix = "# pillarlab-work-precision format ";
inline constexpr const char* kHeader =
    "dt_s,speedup,wall_s,wall_over_reference,stable,curve_err,curve_x_noise,flow_err,flow_x_noise,"
    "shape_err,shape_x_noise,d2min_err,d2min_x_noise,largest_err,largest_x_noise,kind,draws,draw_rule";

inline std::string version_line() { return kVersionLinePrefix + std::to_string(kVersion); }

// The version a `# pillarlab-work-precision format N` line names; 0 for any other line (such as
// the header of a table written without one); -1 for an unreadable N.
inline int version_in(const std::string& line) {
  const std::string prefix = kVersionLinePrefix;
  if (line.rfind(prefix, 0) != 0) return 0;
  const std::string rest = line.substr(prefix.size());
  if (rest.empty() || rest.find_first_not_of("0123456789\r ") != std::string::npos) return -1;
  return std::stoi(rest);
}

// A table without a version line: its version from the header's columns.
inline int version_from_header(const std::vector<std::string>& columns) {
  auto has = [&](const char* name) {
    for (const std::string& c : columns)
      if (c == name) return true;
    return false;
  };
  return has("draw_rule") ? 3 : has("draws") ? 2 : 1;
}

}  // namespace work_precision_format
