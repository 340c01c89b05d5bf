#pragma once
// Reads and checks a run folder (runner/recording.hpp) for the report and the MCAP export. Whatever
// is missing or malformed is an InputError naming the file, the line or key, and the reason, so a
// half-written or hand-edited folder gives one clear message instead of a wrong report.
#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dg::report {

// Bad input (a file the report reads): exit code 2 in dg-report.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Vec3 = std::array<double, 3>;

struct Box {
  Vec3 min, max;
};
struct Cylinder {
  double x, y, radius, z0, z1;
};
struct World {
  Vec3 bounds_min, bounds_max;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  Vec3 goal;
  double agent_radius = 0.0;
};

// One agent's flown states (states.csv), in time order.
struct Track {
  std::vector<double> t;
  std::vector<Vec3> p;
};

// A CSV file's columns after t; empty fields (non-finite values) read as NaN.
struct Series {
  std::vector<std::string> columns;  // without "t"
  std::vector<double> t;
  std::vector<std::vector<double>> values;  // [column][row]
  const std::vector<double>& column(const std::string& name) const;
};

struct Event {
  double t = 0.0;
  std::uint64_t id = 0;
  std::string kind;  // join | leave
  std::vector<int> agents;
  std::vector<Vec3> positions;
};

struct AssignmentRecord {
  double t = 0.0;
  long seq = 0;
  double r = 0.0;
};

// One swarm map the recorder saw (map.jsonl): its occupied voxel centres.
struct MapRecord {
  double t = 0.0;
  double resolution = 0.0;
  std::vector<Vec3> points;
};

struct Run {
  std::string dir;
  World world;
  std::map<int, Track> agents;
  Series dvs;     // x, y, z, r, alpha
  Series safety;  // e_dist, min_agent_distance, min_obstacle_clearance
  std::vector<Event> events;
  std::vector<AssignmentRecord> assignments;
  std::vector<MapRecord> maps;  // empty for a folder recorded before map.jsonl existed
  nlohmann::json metrics;       // checked: the keys the report shows are there with the right types
  std::string params;           // params.yaml as flown; empty for a folder recorded before it existed
};

// Throws InputError.
Run read_run(const std::string& dir);

// world.json's content (runner::world_json); InputError naming `where` and the key otherwise.
World parse_world(const nlohmann::json& j, const std::string& where);

// Read whole, or InputError "PATH: cannot read" (what names a missing file in a run folder).
std::string read_file(const std::string& path);
// Parsed, or InputError naming the file and the parser's reason.
nlohmann::json parse_json(const std::string& text, const std::string& where);

}  // namespace dg::report
