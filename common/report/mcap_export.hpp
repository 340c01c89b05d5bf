#pragma once
// A run folder as an MCAP file that Foxglove opens (dg-report --mcap). Messages are JSON, stamped
// with mission time (log_time 0 is t = 0), on these channels:
//   /world   foxglove.SceneUpdate  at t = 0: obstacles (cubes, cylinders), the mission box, the goal
//   /drones  foxglove.SceneUpdate  every recorded state (20 Hz): a sphere of radius r_a and a label
//                                  per drone; a drone that left is deleted
//   /paths   foxglove.SceneUpdate  each second, every drone's path over that second as a line strip
//                                  that stays, so the flown paths grow as the mission plays
//   /dvs     deformguide.Dvs       the virtual structure: centre, scale r, affine alpha
//   /safety  deformguide.Safety   e_dist, minimum agent distance and obstacle clearance (null when
//                                  there is nothing to measure) and the two collision limits
//   /events  deformguide.Event    every join and leave
//   /map     foxglove.PointCloud  every swarm map of map.jsonl: its occupied voxel centres (float32
//                                  x, y, z); no channel for a folder without maps
#include <string>

#include "report/run_folder.hpp"

namespace dg::report {

// Foxglove's JSON schemas of the channels above (read_asset: foxglove/NAME.json).
struct FoxgloveSchemas {
  std::string scene_update, point_cloud;
};

// Throws std::runtime_error when `path` cannot be written.
void write_mcap(const Run& run, const FoxgloveSchemas& schemas, const std::string& path);

}  // namespace dg::report
