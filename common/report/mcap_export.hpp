#pragma once
// A run folder as an MCAP file that Foxglove opens (dg-report --mcap): the channels of
// report/foxglove.hpp, stamped with mission time (log_time 0 is t = 0): /world at t = 0, /drones at
// every recorded state (20 Hz), /paths each second, /dvs, /safety and /events as recorded, /map at
// every swarm map of map.jsonl (no channel for a folder without maps).
#include <string>

#include "report/foxglove.hpp"
#include "report/run_folder.hpp"

namespace dg::report {

// Throws std::runtime_error when `path` cannot be written.
void write_mcap(const Run& run, const foxglove::Schemas& schemas, const std::string& path);

}  // namespace dg::report
