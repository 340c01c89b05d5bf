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
// The run folder holds no LiDAR points, so there is no foxglove.PointCloud channel.
#include <string>

#include "report/run_folder.hpp"

namespace dg::report {

// scene_update_schema: Foxglove's JSON schema of foxglove.SceneUpdate (read_asset). Throws
// std::runtime_error when `path` cannot be written.
void write_mcap(const Run& run, const std::string& scene_update_schema, const std::string& path);

}  // namespace dg::report
