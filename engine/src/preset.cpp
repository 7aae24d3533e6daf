#include "pillar/preset.h"

#include <cstdlib>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/param_info.h"

namespace pillar {

namespace {
std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
}  // namespace

Preset parse_preset(const std::string& text, const Params& base) {
  Preset preset{"", base};
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    const std::string where = "preset line " + std::to_string(number) + ": ";
    if (eq == std::string::npos) throw ParamError(where + "expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key == "name") {
      preset.name = value;
      continue;
    }
    if (key == "lever-arm") {
      if (value != "half" && value != "radius") throw ParamError(where + "lever-arm is 'half' or 'radius'");
      preset.params.lever_arm = value == "radius" ? LeverArm::Radius : LeverArm::HalfDistance;
      continue;
    }
    const ParamInfo* info = find_param(key);
    if (!info) throw ParamError(where + "unknown parameter '" + key + "'");
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != 0) throw ParamError(where + key + " expects a number, got '" + value + "'");
    info->set(preset.params, v);
  }
  try {
    validate(preset.params);
  } catch (const ParamError& e) {
    throw ParamError("preset '" + preset.name + "': " + e.what());
  }
  return preset;
}

}  // namespace pillar
