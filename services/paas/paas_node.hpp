#pragma once
// dg-paas's DDS adapter around formation::Paas: events, shape, trajectories and the DVS in; a new
// FormationAssignment out after every join, leave or shape change (design.md §2, §4.1).
#include <memory>

#include "formation/paas_host.hpp"

namespace dg::paas {

struct Options {
  std::string shape;  // built-in name or YAML file; empty: wait for dg/formation/shape
  formation::FormationParams params;
  double d_z = formation::kDefaultLayerSpacing;
  formation::Liveness liveness;  // when a planner is gone (formation::PaasHost::liveness)
};

// Runs until a signal. Throws on a bad --shape or when DDS cannot start.
int run(const Options& options);

}  // namespace dg::paas
