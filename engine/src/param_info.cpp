#include "pillar/param_info.h"

namespace pillar {

namespace {
// Builds a row whose getter and setter use one member pointer.
ParamInfo row(std::string key, std::string name, std::string unit, double lo, double hi,
              std::string help, double Params::*member) {
  return ParamInfo{std::move(key), std::move(name), std::move(unit), lo, hi, std::move(help),
                   [member](const Params& p) { return p.*member; },
                   [member](Params& p, double v) { p.*member = v; }};
}
}  // namespace

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> t;
    ParamInfo n{"n", "number of grains N", "", 1, 200000, "grains in the pillar (half large, half small)",
                [](const Params& p) { return double(p.n_grains); },
                [](Params& p, double v) { p.n_grains = int(v); }, true};
    t.push_back(n);
    ParamInfo seed{"seed", "random seed", "", 0, 9007199254740992.0, "seed of the packing generator",
                   [](const Params& p) { return double(p.seed); },
                   [](Params& p, double v) { p.seed = std::uint64_t(v); }, true};
    t.push_back(seed);
    t.push_back(row("kn", "normal stiffness k_n", "N/m", 1e2, 1e6,
                    "grain-grain normal spring (study: 1e4 N/m = 10 N/mm; bars use 2 k_n)",
                    &Params::k_n_N_per_m));
    t.push_back(row("kt-ratio", "tangential stiffness ratio k_t/k_n", "", 0, 1,
                    "k_t = ratio * k_n (study: 2/7)", &Params::k_t_over_k_n));
    t.push_back(row("mu-g", "grain-grain friction mu_g", "", 0, 2,
                    "Coulomb coefficient between grains and with the bars (study: 0.2)",
                    &Params::mu_grain));
    t.push_back(row("mu", "substrate friction mu", "", 0, 2,
                    "grain-substrate Coulomb coefficient (study: 0.23)", &Params::mu_substrate));
    t.push_back(row("g", "gravity g", "m/s^2", 0, 100, "sets substrate friction only (study: 9.81)",
                    &Params::gravity_m_per_s2));
    t.push_back(row("damping", "normal damping gamma_n", "N s/m", 0, 100,
                    "optional viscous normal damping (study: none)",
                    &Params::normal_damping_N_s_per_m));
    t.push_back(row("vc", "bar speed v_c", "m/s", 1e-7, 1.0,
                    "speed of the top bar (study: 1/300 inch/s = 8.4667e-5 m/s)",
                    &Params::bar_speed_m_per_s));
    t.push_back(row("speedup", "bar speed-up S", "", 1, 1e5,
                    "the top bar moves at S v_c (study: 1)", &Params::bar_speedup));
    t.push_back(row("dt", "time step dt", "s", 1e-9, 1e-3,
                    "integration step (study: 1e-5 s); must stay below the stability limit",
                    &Params::dt_s));
    t.push_back(row("skin", "neighbour-list skin", "D", 0.01, 1.0,
                    "Verlet skin in units of D (numerical only)", &Params::skin_over_D));
    t.push_back(row("diameter-large", "large diameter D", "m", 1e-4, 1.0, "study: 6.35e-3 m",
                    &Params::diameter_large_m));
    t.push_back(row("diameter-small", "small diameter d", "m", 1e-4, 1.0, "study: 4.7625e-3 m",
                    &Params::diameter_small_m));
    t.push_back(row("mass-large", "large grain mass", "kg", 1e-6, 1.0, "study: 0.80e-3 kg",
                    &Params::mass_large_kg));
    t.push_back(row("mass-small", "small grain mass", "kg", 1e-6, 1.0, "study: 0.45e-3 kg",
                    &Params::mass_small_kg));
    return t;
  }();
  return table;
}

const ParamInfo* find_param(const std::string& key) {
  for (const ParamInfo& info : param_table())
    if (info.key == key) return &info;
  return nullptr;
}

}  // namespace pillar
