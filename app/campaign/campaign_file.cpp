#include "campaign_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/param_info.h"
#include "pillar/work_precision.h"

namespace cli {

namespace {

constexpr int kMaxRuns = 10000;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(trim(item));
  if (!text.empty() && text.back() == ',') items.emplace_back();
  return items;
}

// The campaign's own keys, besides the parameters of `pillarlab-cli run --help`.
const std::vector<std::string> kRunKeys{"strain", "every", "samples-per-frame", "accuracy"};

std::string allowed_keys() {
  std::string keys = "name, strain, every, samples-per-frame, accuracy, vary <parameter>, when <axis> = <value>: ..., "
                     "lever-arm";
  for (const pillar::ParamInfo& info : pillar::param_table()) keys += ", " + info.key;
  return keys;
}

bool is_parameter(const std::string& key) { return key == "lever-arm" || pillar::find_param(key) != nullptr; }

// The shortest text that reads back as v: 0.0009, not 0.00089999999999999998.
std::string shortest_text(double v) {
  char text[40];
  if (v == std::floor(v) && std::abs(v) < 1e15) {  // whole numbers as such: 64000, not 6.4e+04
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

// The value as the campaign keeps it: numbers in one spelling (0.20 and 0.2 are one value),
// checked against what the key allows.
std::string checked_value(const std::string& key, const std::string& value, const std::string& where) {
  if (value.empty()) throw CampaignError(where + key + " has no value");
  if (key == "accuracy") {
    if (value != "exact" && value != "fastest")
      throw CampaignError(where + "accuracy is 'exact' (the parameters as given) or 'fastest' (the fastest setting "
                                  "within the noise floor), got '" + value + "'");
    return value;
  }
  if (key == "lever-arm") {
    if (value != "half" && value != "radius")
      throw CampaignError(where + "lever-arm is 'half' (the study's) or 'radius' (LAMMPS's), got '" + value + "'");
    return value;
  }
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size() || !std::isfinite(v))
    throw CampaignError(where + key + " expects a number, got '" + value + "'");
  double lo = 0, hi = 0;
  bool integer = false;
  std::string what = key;
  if (const pillar::ParamInfo* info = pillar::find_param(key)) {
    lo = info->min_value;
    hi = info->max_value;
    integer = info->integer;
    what = info->name + " (" + key + ")";
  } else if (key == "strain") {
    lo = 1e-9;
    hi = 0.9;
  } else if (key == "every") {
    lo = 1e-9;
    hi = 0.9;
  } else if (key == "samples-per-frame") {
    lo = 1;
    hi = 10000;
    integer = true;
  }
  if (integer && v != std::floor(v)) throw CampaignError(where + what + " must be a whole number, got '" + value + "'");
  if (!(v >= lo && v <= hi)) {
    char range[96];
    std::snprintf(range, sizeof range, "%g to %g", lo, hi);
    throw CampaignError(where + what + " = " + value + " is out of range; allowed: " + range);
  }
  return shortest_text(v);
}

struct Setting {
  std::string value;
  int line = 0;
};

struct Axis {
  std::string key;
  std::vector<std::string> values;
  int line = 0;
};

struct Override {
  std::vector<std::pair<std::string, std::string>> when;  // axis key, value
  std::string key, value;
  int line = 0;
  bool used = false;
};

// The run's files are named after its axis values: "n1000_seed2".
std::string run_name(const std::vector<Axis>& axes, const std::vector<size_t>& pick, const std::string& fallback) {
  if (axes.empty()) return fallback;
  std::string name;
  for (size_t a = 0; a < axes.size(); ++a) {
    if (a) name += "_";
    name += axes[a].key + axes[a].values[pick[a]];
  }
  return name;
}

}  // namespace

Campaign parse_campaign(const std::string& text, const std::string& path) {
  Campaign c;
  c.path = path;
  c.name = std::filesystem::path(path).stem().string();
  std::map<std::string, Setting> base;
  std::vector<Axis> axes;
  std::vector<Override> overrides;
  auto where_at = [&](int line) { return path + ":" + std::to_string(line) + ": "; };

  std::istringstream in(text);
  std::string raw;
  for (int number = 1; std::getline(in, raw); ++number) {
    const std::string line = trim(raw.substr(0, raw.find('#')));
    if (line.empty()) continue;
    const std::string where = where_at(number);
    if (line.rfind("when ", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon == std::string::npos)
        throw CampaignError(where + "expected 'when <axis> = <value>[, <axis> = <value>]: <key> = <value>'");
      Override o;
      o.line = number;
      for (const std::string& cond : split_list(line.substr(5, colon - 5))) {
        const size_t eq = cond.find('=');
        if (eq == std::string::npos) throw CampaignError(where + "a 'when' condition is '<axis> = <value>', got '" + cond + "'");
        o.when.push_back({trim(cond.substr(0, eq)), trim(cond.substr(eq + 1))});
      }
      const std::string assignment = trim(line.substr(colon + 1));
      const size_t eq = assignment.find('=');
      if (eq == std::string::npos) throw CampaignError(where + "after 'when ...:' comes '<key> = <value>'");
      o.key = trim(assignment.substr(0, eq));
      if (!is_parameter(o.key) && std::find(kRunKeys.begin(), kRunKeys.end(), o.key) == kRunKeys.end())
        throw CampaignError(where + "unknown key '" + o.key + "'; allowed: " + allowed_keys());
      o.value = checked_value(o.key, trim(assignment.substr(eq + 1)), where);
      overrides.push_back(o);
      continue;
    }
    const size_t eq = line.find('=');
    if (eq == std::string::npos) throw CampaignError(where + "expected 'key = value', got '" + line + "'");
    std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (key.rfind("vary ", 0) == 0) {
      Axis axis;
      axis.key = trim(key.substr(5));
      axis.line = number;
      if (!is_parameter(axis.key))
        throw CampaignError(where + "'vary " + axis.key + "': an axis is a parameter of 'pillarlab-cli run --help'");
      for (const Axis& a : axes)
        if (a.key == axis.key) throw CampaignError(where + "'vary " + axis.key + "' is given twice (line " + std::to_string(a.line) + " and here)");
      if (base.count(axis.key))
        throw CampaignError(where + axis.key + " is both a base value (line " + std::to_string(base[axis.key].line) + ") and an axis");
      for (const std::string& v : split_list(value)) {
        if (v.empty()) throw CampaignError(where + "'vary " + axis.key + "' has an empty value; give its values separated by commas");
        const std::string checked = checked_value(axis.key, v, where);
        if (std::find(axis.values.begin(), axis.values.end(), checked) != axis.values.end())
          throw CampaignError(where + "'vary " + axis.key + "' lists " + v + " twice: that would run the same run twice");
        axis.values.push_back(checked);
      }
      if (axis.values.empty()) throw CampaignError(where + "'vary " + axis.key + "' has no values; give them separated by commas");
      axes.push_back(axis);
      continue;
    }
    if (key == "name") {
      if (value.empty() || value.find_first_of("/\\") != std::string::npos)
        throw CampaignError(where + "name is a word for the campaign's folder, without '/'");
      c.name = value;
      continue;
    }
    if (!is_parameter(key) && std::find(kRunKeys.begin(), kRunKeys.end(), key) == kRunKeys.end())
      throw CampaignError(where + "unknown key '" + key + "'; allowed: " + allowed_keys());
    if (base.count(key))
      throw CampaignError(where + "'" + key + "' is set twice (line " + std::to_string(base[key].line) + " and here)");
    for (const Axis& a : axes)
      if (a.key == key) throw CampaignError(where + key + " is both an axis (line " + std::to_string(a.line) + ") and a base value");
    base[key] = {checked_value(key, value, where), number};
  }
  if (!base.count("strain"))
    throw CampaignError(path + ": no 'strain = ...' line; every run needs its target strain (0 < strain < 0.9)");
  for (Override& o : overrides)
    for (const auto& [key, value] : o.when) {
      const auto axis = std::find_if(axes.begin(), axes.end(), [&](const Axis& a) { return a.key == key; });
      if (axis == axes.end()) throw CampaignError(where_at(o.line) + "'when " + key + " = ...': " + key + " is not an axis (vary " + key + " = ...)");
      const std::string v = checked_value(key, value, where_at(o.line));
      if (std::find(axis->values.begin(), axis->values.end(), v) == axis->values.end())
        throw CampaignError(where_at(o.line) + "'when " + key + " = " + value + "' matches no run: " + key + " is never " + value);
    }

  // accuracy = fastest: dt and the bar speed-up from the work-precision table.
  c.accuracy = base.count("accuracy") ? base["accuracy"].value : "exact";
  std::optional<pillar::WorkPrecisionRow> fastest;
  if (c.accuracy == "fastest") {
    for (const char* key : {"dt", "speedup"}) {
      if (base.count(key))
        throw CampaignError(where_at(base[key].line) + std::string(key) + " is chosen by 'accuracy = fastest'; remove it, or use accuracy = exact");
      for (const Axis& a : axes)
        if (a.key == key) throw CampaignError(where_at(a.line) + std::string(key) + " is chosen by 'accuracy = fastest'; vary it with accuracy = exact");
    }
    fastest = pillar::WorkPrecisionTable::builtin().fastest_within_noise();
    if (!fastest) throw CampaignError(path + ": accuracy = fastest, but the work-precision table has no setting within the noise floor");
    char note[200];
    std::snprintf(note, sizeof note,
                  "accuracy = fastest: dt = %g s, bar speed-up S = %g, the fastest setting within the noise floor "
                  "(%.2g x the floor at worst, %.2g %% error, measured at N = 1000)",
                  fastest->dt_s, fastest->speedup, fastest->largest_x_noise, 100 * fastest->largest_err);
    c.accuracy_note = note;
  }

  // Every combination of the axes, the first axis slowest.
  std::vector<size_t> pick(axes.size(), 0);
  size_t total = 1;
  for (const Axis& a : axes) {
    total *= a.values.size();
    if (total > size_t(kMaxRuns))
      throw CampaignError(path + ": the axes make more than " + std::to_string(kMaxRuns) + " runs");
  }
  for (size_t k = 0; k < total; ++k) {
    std::map<std::string, Setting> s = base;
    for (size_t a = 0; a < axes.size(); ++a) s[axes[a].key] = {axes[a].values[pick[a]], axes[a].line};
    for (Override& o : overrides) {
      const bool match = std::all_of(o.when.begin(), o.when.end(), [&](const auto& cond) {
        return s[cond.first].value == checked_value(cond.first, cond.second, "");
      });
      if (!match) continue;
      if (c.accuracy == "fastest" && (o.key == "dt" || o.key == "speedup"))
        throw CampaignError(where_at(o.line) + o.key + " is chosen by 'accuracy = fastest'; remove it, or use accuracy = exact");
      s[o.key] = {o.value, o.line};
      o.used = true;
    }
    CampaignRun run;
    run.name = run_name(axes, pick, c.name);
    const std::string where = path + ": run '" + run.name + "': ";
    run.strain = std::strtod(s["strain"].value.c_str(), nullptr);
    if (s.count("every")) run.every = std::strtod(s["every"].value.c_str(), nullptr);
    if (s.count("samples-per-frame")) run.samples_per_frame = std::atoi(s["samples-per-frame"].value.c_str());
    if (!(run.every <= run.strain))
      throw CampaignError(where_at(s.count("every") ? s["every"].line : s["strain"].line) + "run '" + run.name +
                          "': every (strain between frames) must not exceed its strain");
    for (const pillar::ParamInfo& info : pillar::param_table())
      if (s.count(info.key)) {
        info.set(run.params, std::strtod(s[info.key].value.c_str(), nullptr));
        run.settings.push_back({info.key, s[info.key].value});
      }
    if (fastest) {
      run.params.dt_s = fastest->dt_s;
      run.params.bar_speedup = fastest->speedup;
      run.settings.push_back({"dt", shortest_text(fastest->dt_s)});
      run.settings.push_back({"speedup", shortest_text(fastest->speedup)});
    }
    if (s.count("lever-arm")) {
      run.params.lever_arm = s["lever-arm"].value == "radius" ? pillar::LeverArm::Radius : pillar::LeverArm::HalfDistance;
      run.settings.push_back({"lever-arm", s["lever-arm"].value});
    }
    for (const char* key : {"strain", "every", "samples-per-frame"}) {
      const std::string v = s.count(key) ? s[key].value
                                         : checked_value(key, key == std::string("every") ? "0.001" : "10", "");
      run.settings.push_back({key, v});
    }
    std::sort(run.settings.begin(), run.settings.end());
    try {
      pillar::validate(run.params);
    } catch (const pillar::ParamError& e) {
      throw CampaignError(where + e.what());
    }
    for (const CampaignRun& other : c.runs) {
      if (other.settings == run.settings)
        throw CampaignError(path + ": runs '" + other.name + "' and '" + run.name +
                            "' are the same run; change an axis or an override so that each run differs");
      if (other.name == run.name) throw CampaignError(path + ": two runs would be named '" + run.name + "'");
    }
    c.runs.push_back(run);
    for (size_t a = axes.size(); a-- > 0;) {  // the next combination, the last axis fastest
      if (++pick[a] < axes[a].values.size()) break;
      pick[a] = 0;
    }
  }
  for (const Override& o : overrides)
    if (!o.used) throw CampaignError(where_at(o.line) + "this 'when' matches no run");
  return c;
}

Campaign read_campaign(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CampaignError("cannot read campaign file '" + path + "'" +
                               (std::filesystem::exists(path) ? ": permission denied?" : ": it does not exist"));
  std::stringstream text;
  text << in.rdbuf();
  return parse_campaign(text.str(), path);
}

}  // namespace cli
