#pragma once
// The one table of input bounds (docs/design.md §6.5): how many drones, how far, how fast, how large
// a shape, a world or a file may be. Every reader of input (the scenario and shape loaders, the
// message validators, PAAS, the command lines) checks against these values before it builds
// anything, so an absurd file, sample or flag is refused in milliseconds, naming its bound, instead
// of costing gigabytes or hours or flying the swarm out of the world. They are not tuning: no
// mission flies better or worse for them, so they are constants, not parameter-file keys
// (docs/decisions.md D40). Each is far above what a real mission uses.
#include <cstddef>
#include <string>

namespace dg::limits {

// Drones and missions.
inline constexpr int kMaxAgentId = 4095;           // ids are 0..4095 (idl/Common.idl MAX_AGENT_ID)
inline constexpr int kMaxAgents = 1024;            // drones in a mission at once (FormationAssignment.slots)
inline constexpr int kMaxEventAgents = 256;        // drones one JOIN or LEAVE names (SwarmEvent.agents)
inline constexpr int kMaxEvents = 1024;            // events of a scenario
inline constexpr double kMaxSpeed = 50.0;          // v_max [m/s]
inline constexpr double kMaxAcceleration = 100.0;  // a_max [m/s²]
inline constexpr double kMaxMissionTime = 3600.0;  // a scenario's limits.time [s]

// Space. A world box lies within ±kMaxWorldCoordinate on every axis; a position a sample carries
// (an event's, a goal, odometry, a cloud) within the same plus kCoordinateMargin, which is what a
// validator knows without the mission's own box. Point clouds are floats: at 1.1 km their step is
// 0.1 mm, and the swarm map's octree reaches ±6.5 km at its 0.2 m voxels.
inline constexpr double kMaxWorldCoordinate = 1000.0;  // [m]
inline constexpr double kCoordinateMargin = 100.0;     // [m]
inline constexpr double kMaxCoordinate = kMaxWorldCoordinate + kCoordinateMargin;
// The swarm map's dense grid over the world box (map::OccupancyMap), at the map's resolution.
inline constexpr int kMaxGridAxisCells = 4096;
inline constexpr long kMaxGridCells = 1L << 24;
inline constexpr double kMaxWidth = 2 * kMaxWorldCoordinate;  // a formation's desired y-extent [m]
inline constexpr int kMaxObstacles = 1000;  // boxes and cylinders of a world, gap walls and forests expanded
inline constexpr int kMaxKeepClear = 100;   // keep_clear points of one forest

// Formation shapes (the bounds of idl/FormationShape.idl).
inline constexpr int kMaxLayers = 32;
inline constexpr int kMaxVertices = 1024;           // per ring
inline constexpr int kMaxHoles = 16;                // per layer
inline constexpr double kMaxShapeCoordinate = 1e6;  // |x|, |y| of a vertex, in the shape's own units
inline constexpr double kMinAreaRatio = 1e-4;       // a layer's area over its bounding box's diagonal²

// Files and processes.
inline constexpr std::size_t kMaxFileBytes = 1 << 20;  // a YAML file: scenario, shape or parameters
inline constexpr int kMaxThreads = 256;
// Missions a benchmark flies per scenario or per cell (dg-bench --seeds, gap --trials): at a few
// seconds each, more is days of machine time.
inline constexpr int kMaxBenchRuns = 10000;

// Short form of a number ("1024", "0.0001", "1e+300"), as every limit message prints it.
std::string number(double v);
// The reason every refusal of a count gives, naming the bound: "100000 vertices, more than the
// limit of 1024".
std::string too_many(double count, double bound, const std::string& what);
// |v| <= bound, false for NaN.
bool within(double v, double bound);
// The reason a coordinate is refused: "positions[0].x = 1e+300 m is outside ±1100 m".
std::string outside(const std::string& name, double v, double bound, const std::string& unit = "m");

}  // namespace dg::limits
