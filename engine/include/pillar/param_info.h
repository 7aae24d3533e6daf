// A table describing each user-editable parameter: name, unit, range, help.
// It feeds validation, the CLI options, and (later) the GUI's parameter panel.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "pillar/params.h"

namespace pillar {

struct ParamInfo {
  std::string key;   // CLI option without dashes, e.g. "kn"
  std::string name;  // what users read, e.g. "normal stiffness k_n"
  std::string unit;  // SI unit of the stored value
  double min_value;  // allowed range, inclusive
  double max_value;
  std::string help;
  std::function<double(const Params&)> get;
  std::function<void(Params&, double)> set;
  bool integer = false;
};

const std::vector<ParamInfo>& param_table();
const ParamInfo* find_param(const std::string& key);

}  // namespace pillar
