#pragma once
// dg-record's DDS adapter (design.md §2, §7): hears the drones' odometry, the DVS, the assignments, the
// swarm events and the swarm map, and writes the run folder of runner/recording.hpp — the same files as
// `dg-run --out` — with the same metrics (runner/meter.hpp) when it knows the scenario.
//
// Mission time 0 is the first JOIN heard (dg-ctl start plays the scenario's start first). The
// metrics are sampled every 10 ms of mission time from the latest odometry of each drone, held
// between messages: run dg-sim with --odom-rate 100 for the full design.md §7 rate. Compute times are
// each service's own and are not in this summary.
//
// With a scenario, dg-record also writes DIR/done.json {"t": mission seconds} at the first sample
// where dg-run --inproc would stop the mission: every scenario event heard and recovered, and the
// swarm formed at the goal (runner::MissionMeter::done). dg-launch ends the run on it.
#include <string>

namespace dg::record {

struct Options {
  std::string out;       // run folder
  std::string scenario;  // world, radius, goal and time limit for the metrics; empty: no metrics.json
  // Mission s a joined drone may go unheard before dg-record opens one more participant for the
  // drones it does not hear (at most kMaxRepairs): one that a stalled key exchange cut off from a
  // dg-sim pairs up afresh, and the measurements so far are kept, which a restart would lose.
  double repair_after_s = 5.0;
};

inline constexpr int kMaxRepairs = 3;

int run(const Options& options);

}  // namespace dg::record
