#pragma once
// dg-paas's DDS adapter around formation::Paas: events, shape, trajectories and the DVS in; a new
// FormationAssignment out after every join, leave or shape change (design.md §2, §4.1).
#include <memory>

#include "formation/paas.hpp"

namespace dg::paas {

struct Options {
  std::string shape;  // built-in name or YAML file; empty: wait for dg/formation/shape
  formation::FormationParams params;
  double d_z = formation::kDefaultLayerSpacing;
  // A drone whose planner sent nothing for this long (mission s) leaves: six missed plans at 5 Hz,
  // so the LEAVE goes out within the 1.5 s of issue 9 (1.07-1.25 s after a kill -9, 19 loaded runs).
  // A LEAVE is for good: at 1 s a loaded ctest run once took three healthy drones as gone.
  double silent_s = 1.25;
};

// Runs until a signal. Throws on a bad --shape or when DDS cannot start.
int run(const Options& options);

}  // namespace dg::paas
