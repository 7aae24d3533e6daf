// The analysis sidecar file (run.analysis.h5): measurements of a trajectory as tables of columns,
// each column with its unit, never inside the trajectory itself.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace pillar {

struct Column {
  std::string name;  // e.g. "stress_mgmu_per_D"
  std::string unit;  // e.g. "m g mu / D" or "N m-1"; empty for pure numbers
  std::vector<double> values;
};

class AnalysisFile {
 public:
  // Creates (overwrites) the file and records which trajectory it describes.
  AnalysisFile(const std::string& path, const std::string& trajectory_path);
  ~AnalysisFile();
  // Writes /<group>/<column> datasets (all columns the same length) with unit attributes.
  void write_table(const std::string& group, const std::vector<Column>& columns);
  void write_attribute(const std::string& group, const std::string& name, double value);
  void write_attribute(const std::string& group, const std::string& name, const std::string& value);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes the same table as CSV: a header of "name [unit]" and one row per entry.
void write_csv(const std::string& path, const std::vector<Column>& columns);

}  // namespace pillar
