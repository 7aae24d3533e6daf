// The periodic soft-disc system of the packing stage (docs/model.md §2), in units of D and eps.
// Pair potential U(r) = eps[(s/r)^12 - 2 (s/r)^6] + eps for r < s (shifted by +eps so that it
// vanishes beyond contact; forces are unchanged), s = r_i + r_j.
#pragma once
#include <functional>
#include <vector>

#include "cell_grid.h"
#include "incidence.h"
#include "thread_pool.h"

namespace pillar {

class PackingSystem {
 public:
  // threads: 0 = all cores. The results do not depend on it (see parallel.h).
  PackingSystem(std::vector<double> x, std::vector<double> y, std::vector<double> radius,
                double box_x, double box_y, int threads = 1);

  int size() const { return int(x_.size()); }
  double box_x() const { return box_x_; }
  double box_y() const { return box_y_; }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& radius() const { return r_; }
  // Grains are kept in the order of the cells of the last neighbour rebuild (for cache locality
  // and so that each thread's slice is one region); original_index()[k] is where grain k started.
  const std::vector<int>& original_index() const { return original_; }

  // Scales the box and all positions affinely by `factor`.
  void scale_box(double factor);
  // Energy (eps), forces (eps/D) into fx, fy; returns total energy. Also sets virial_.
  double compute(std::vector<double>& fx, std::vector<double>& fy);
  // Virial pressure (eps/D^2) of the last compute(): p = -(1/2A) sum r dU/dr.
  double pressure() const { return virial_ / (2.0 * box_x_ * box_y_); }
  // Largest overlap (in D) of the current configuration.
  double max_overlap() const;
  double area_fraction() const;

  // FIRE minimisation (Bitzek et al. 2006) until the relative change of energy per particle
  // between iterations is below energy_tolerance, or the energy vanishes (no overlaps).
  // Returns the number of iterations. `cancelled` (may be empty) is asked every
  // kCancelCheckIterations iterations; true throws pillar::Cancelled.
  static constexpr long kCancelCheckIterations = 32;
  long minimise(double energy_tolerance, const std::function<bool()>& cancelled = {},
                long max_iterations = 2000000);

  void move(int i, double dx, double dy);

 private:
  void wrap(int i);
  void build_neighbours();
  void build_incidence();
  double compute_one_thread(std::vector<double>& fx, std::vector<double>& fy);
  // One pair's energy (eps), -r dU/dr (the virial term) and force on i (eps/D); false if apart.
  struct PairTerm {
    double energy = 0, virial = 0, fx = 0, fy = 0;
  };
  bool pair_term(size_t k, double hx, double hy, PairTerm& t) const;
  void sort_by_cells();
  bool needs_rebuild() const;

  std::vector<double> x_, y_, r_;
  std::vector<int> original_;
  std::vector<double> vx_, vy_;  // FIRE velocities, members so that a rebuild can reorder them
  double box_x_, box_y_;
  double skin_ = 0.1;  // D; near jamming grains barely move, so rebuilds are rare
  bool all_pairs_ = false;  // small boxes: fewer than 3 cells a side
  ThreadPool* pool_;  // shared, not owned
  std::vector<int> pair_i_, pair_j_;
  // Force of each pair on its i (written in parallel), summed per grain in pair order.
  std::vector<double> pair_fx_, pair_fy_, pair_energy_, pair_virial_;
  Incidence incidence_;
  std::vector<double> x_ref_, y_ref_;
  CellGrid grid_;
  double virial_ = 0;
};

}  // namespace pillar
