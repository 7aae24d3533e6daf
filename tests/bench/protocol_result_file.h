// One run's statistics (bench::ProtocolResult) in a small text file, so that bench_work_precision
// can reuse the reference replicas (each about 20 minutes) when it sweeps new settings later.
// The file holds numbers only, printed with 17 digits, so a reloaded run compares bit for bit.
// A file that does not parse is treated as missing: the run is made again and the file rewritten.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "protocol_run.h"

namespace bench {

// The file of one run: the pillar, the strain, the setting and the draw (replica) it started from.
inline std::string result_file_name(const std::string& dir, int n, double strain, double dt_s, double speedup,
                                    int draw) {
  char name[160];
  std::snprintf(name, sizeof name, "/n%d_strain%g_dt%g_S%g_draw%d.txt", n, strain, dt_s, speedup, draw);
  return dir + name;
}

inline void save_result(const ProtocolResult& r, const std::string& file) {
  std::ofstream out(file + ".tmp");
  out.precision(17);
  auto list = [&](const char* key, const std::vector<double>& v) {
    out << key << ' ' << v.size();
    for (double x : v) out << ' ' << x;
    out << '\n';
  };
  out << "pillarlab_protocol_result 1\n";
  out << "stable " << (r.stable ? 1 : 0) << "\nwall_s " << r.wall_s << "\nflow_stress " << r.flow_stress
      << "\nmean_d2min_R2 " << r.mean_d2min_R2 << '\n';
  list("stress_bins", r.stress_bins);
  list("left_over_W0", r.boundary.left_over_W0);
  list("right_over_W0", r.boundary.right_over_W0);
  out << "failure " << r.failure << '\n';
  out.close();
  if (out) std::rename((file + ".tmp").c_str(), file.c_str());  // never a half-written result
}

// One number; also "nan" and "inf", which operator>> does not read.
inline bool read_number(std::istream& in, double* x) {
  std::string word;
  if (!(in >> word)) return false;
  char* end = nullptr;
  *x = std::strtod(word.c_str(), &end);
  return end && *end == '\0' && end != word.c_str();
}

// False when the file is missing or not a complete result.
inline bool load_result(const std::string& file, ProtocolResult* r) {
  std::ifstream in(file);
  std::string key;
  int version = 0;
  if (!(in >> key >> version) || key != "pillarlab_protocol_result" || version != 1) return false;
  ProtocolResult out;
  auto list = [&](const char* expected, std::vector<double>* v) {
    size_t count = 0;
    if (!(in >> key >> count) || key != expected || count > 100000) return false;
    v->resize(count);
    for (double& x : *v)
      if (!read_number(in, &x)) return false;
    return true;
  };
  int stable = 0;
  if (!(in >> key >> stable) || key != "stable") return false;
  out.stable = stable == 1;
  if (!(in >> key) || key != "wall_s" || !read_number(in, &out.wall_s)) return false;
  if (!(in >> key) || key != "flow_stress" || !read_number(in, &out.flow_stress)) return false;
  if (!(in >> key) || key != "mean_d2min_R2" || !read_number(in, &out.mean_d2min_R2)) return false;
  if (!list("stress_bins", &out.stress_bins) || !list("left_over_W0", &out.boundary.left_over_W0) ||
      !list("right_over_W0", &out.boundary.right_over_W0))
    return false;
  if (!(in >> key) || key != "failure") return false;
  std::getline(in, out.failure);
  if (!out.failure.empty() && out.failure.front() == ' ') out.failure.erase(0, 1);
  *r = out;
  return true;
}

}  // namespace bench
