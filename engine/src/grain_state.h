// Hot per-grain data as a structure of arrays. Every array has N entries; SI units.
#pragma once
#include <cstdint>
#include <vector>

#include "pillar/packing.h"

namespace pillar {

struct GrainState {
  std::vector<double> x, y;          // centre (m)
  std::vector<double> vx, vy;        // velocity (m/s)
  std::vector<double> omega;         // angular velocity (rad/s)
  std::vector<double> fx, fy;        // total force of the last step (N)
  std::vector<double> torque;        // total torque of the last step (N m)
  std::vector<double> ext_fx, ext_fy, ext_torque;  // constant external load (tests; usually 0)
  std::vector<double> radius;        // (m)
  std::vector<double> mass;          // (kg)
  std::vector<double> inv_mass;      // (1/kg)
  std::vector<double> inv_inertia;   // 1 / (m R^2 / 2) (1/(kg m^2))
  // The substrate rule's per-grain constants (docs/model.md §3), fixed by the parameters: computed
  // once (World::Impl::init_from) rather than with a division per grain per step.
  std::vector<double> friction_force;   // m g mu (N)
  std::vector<double> friction_torque;  // T_max = (2/3) m g mu R (N m)
  std::vector<double> stick_omega;      // xi_omega = 4 g mu dt / (3 R) (rad/s)
  std::vector<double> ut_top, ut_bottom;  // grain-bar shear history (m), 0 without contact
  // 1 where v = 0 and omega = 0 at the contact stage (written by the kick and drift, the last
  // stage to change v before it): the pair loop tells a resting contact from two bytes instead
  // of six velocities.
  std::vector<unsigned char> at_rest;
  std::vector<Species> species;
  std::vector<int> id;
  bool has_external = false;

  int size() const { return int(x.size()); }
  void resize(int n);
};

}  // namespace pillar
