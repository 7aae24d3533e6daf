#include "cli_args.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "pillar/param_info.h"

namespace cli {

Args::Args(const std::vector<std::string>& words, const std::set<std::string>& flags) {
  for (size_t k = 0; k < words.size(); ++k) {
    const std::string& w = words[k];
    if (w.rfind("--", 0) != 0 || w.size() == 2) {
      positional_.push_back(w);
      continue;
    }
    std::string key = w.substr(2), value;
    const size_t eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (flags.count(key)) {
      flags_.insert(key);
      continue;
    } else {
      if (k + 1 >= words.size()) throw UsageError("option --" + key + " needs a value");
      value = words[++k];
    }
    values_[key] = value;
  }
}

std::optional<std::string> Args::get(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

double Args::number(const std::string& key, double fallback) const {
  auto v = get(key);
  if (!v) return fallback;
  char* end = nullptr;
  const double d = std::strtod(v->c_str(), &end);
  if (end == v->c_str() || *end != 0)
    throw UsageError("option --" + key + " expects a number, got '" + *v + "'");
  return d;
}

int Args::whole_number(const std::string& key, int fallback, int lo, int hi) const {
  const double d = number(key, fallback);
  if (!(d >= lo && d <= hi && d == std::floor(d)))
    throw UsageError("--" + key + " must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + get(key).value_or("") + "'");
  return int(d);
}

void Args::check_known(const std::set<std::string>& allowed, bool allow_params) const {
  for (const auto& [key, value] : values_) {
    if (allowed.count(key)) continue;
    if (allow_params && (pillar::find_param(key) || key == "lever-arm")) continue;
    throw UsageError("unknown option --" + key + " (see --help)");
  }
}

void Args::apply_params(pillar::Params& p) const {
  for (const pillar::ParamInfo& info : pillar::param_table())
    if (has(info.key)) info.set(p, number(info.key, 0));
  if (auto lever = get("lever-arm")) {
    if (*lever == "half") p.lever_arm = pillar::LeverArm::HalfDistance;
    else if (*lever == "radius") p.lever_arm = pillar::LeverArm::Radius;
    else throw UsageError("--lever-arm must be 'half' (the study's) or 'radius' (LAMMPS's), got '" + *lever + "'");
  }
}

std::string param_help() {
  std::ostringstream s;
  const pillar::Params defaults;
  for (const pillar::ParamInfo& info : pillar::param_table()) {
    s << "  --" << info.key;
    if (!info.unit.empty()) s << " <" << info.unit << ">";
    s << "\n      " << info.name << ": " << info.help << "; default " << info.get(defaults)
      << ", allowed " << info.min_value << " .. " << info.max_value << "\n";
  }
  s << "  --lever-arm half|radius\n      lever arm of tangential forces: 'half' = r_ij/2 (the "
       "study's, default), 'radius' = R_i (LAMMPS gran/hooke/history)\n";
  return s.str();
}

}  // namespace cli
