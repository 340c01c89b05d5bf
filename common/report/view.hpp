#pragma once
// The data of a report page as the viewer (web/report) reads it: a run thinned to what a browser
// draws smoothly, or a benchmark's JSON recognised and checked. Both carry "kind" for the viewer.
#include <string>

#include <nlohmann/json.hpp>

#include "report/run_folder.hpp"

namespace dg::report {

// {"kind": "run", title, metrics, world, thresholds, agents, dvs, safety, events, assignments}.
// Tracks and the DVS at 10 Hz (the replay interpolates); the safety series cut to a few thousand
// points keeping each bucket's worst value (max e_dist, min distances), so no dip disappears.
nlohmann::json run_view(const Run& run, const std::string& title);

// {"kind": "live", title, world, thresholds}: dg-viz's page, which gets the rest from its WebSocket.
nlohmann::json live_view(const World& world, const std::string& title);

// {"kind": "bench", "bench": "gap" | "paas" | "scale" | "latency", title, rows} from the JSON of dg-bench gap,
// dg-bench paas, dg-bench scale or dg-latency, told apart by their keys. InputError naming the file otherwise.
nlohmann::json bench_view(const std::string& path);

}  // namespace dg::report
