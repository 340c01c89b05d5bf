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
  double silent_s;  // a planner silent this long (mission s) is gone (formation::PaasHost::silent)
};

// Runs until a signal. Throws on a bad --shape or when DDS cannot start.
int run(const Options& options);

}  // namespace dg::paas
