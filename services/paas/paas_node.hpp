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
  // A drone whose planner sent nothing for this long leaves. Twice the agents' own 1 s: for them a
  // silent neighbour's plan is dropped until it speaks again, a LEAVE is for good.
  double silent_s = 2.0;
};

// Runs until a signal. Throws on a bad --shape or when DDS cannot start.
int run(const Options& options);

}  // namespace dg::paas
