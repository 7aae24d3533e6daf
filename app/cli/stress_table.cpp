#include "stress_table.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace cli {

StressTable::StressTable(const std::string& path, const pillar::Params& params,
                         const std::vector<pillar::Observables>& previous)
    : path_(path), units_(params) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  std::fprintf(file_,
               "step,time_s,strain,bar_position_m,bar_force_N,width_m,stress_N_per_m,bar_work_J,"
               "time_R_over_vc,bar_force_mgmu,width_D,stress_mgmu_per_D\n");
  for (const auto& o : previous) add(o);
}

StressTable::~StressTable() {
  if (file_) std::fclose(file_);
}

void StressTable::add(const pillar::Observables& o) {
  std::fprintf(file_, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
               static_cast<long long>(o.step), o.time_s, o.strain, o.bar_top_y_m, o.bar_force_N,
               o.width_m, o.stress_N_per_m, o.bar_work_J, o.time_s / units_.time_s,
               o.bar_force_N / units_.force_N, o.width_m / units_.length_m,
               o.stress_N_per_m / units_.stress_N_per_m);
  std::fflush(file_);
}

}  // namespace cli
