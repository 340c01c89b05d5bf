#pragma once
// dg-guidance's DDS adapter around guidance::Guidance (design.md §2, §4.3–4.4): map, assignment, goal
// and agent trajectories in; a DVS trajectory out at 5 Hz.
#include <string>

#include "guidance/guidance.hpp"

namespace dg::guidance_node {

struct Options {
  guidance::GuidanceParams params;
  double rate_hz;
  double lead_s;             // a plan starts this far in the future: compute time + link delay
  double unheard_restart_s;  // util::PeerWatch's window
  std::string delivery_out;  // non-empty: how the agents' trajectories arrived (dds/delivery.hpp), JSON at exit
};

int run(const Options& options);

}  // namespace dg::guidance_node
