#pragma once
// dg-paas's DDS adapter around formation::Paas: events, shape, trajectories and the DVS in; a new
// FormationAssignment out after every join, leave or shape change (DESIGN §2, §5.1).
#include <memory>

#include "formation/paas.hpp"

namespace dg::paas {

struct Options {
  std::string shape;  // built-in name or YAML file; empty: wait for dg/formation/shape
  formation::FormationParams params;
  double d_z = formation::kDefaultLayerSpacing;
  double silent_s = 1.0;  // a drone whose planner sent nothing for this long leaves, as the agents judge it
};

// Runs until a signal. Throws on a bad --shape or when DDS cannot start.
int run(const Options& options);

}  // namespace dg::paas
