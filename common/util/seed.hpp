#pragma once
// Seeds for independent, reproducible random streams (per drone, per trial) derived from one seed:
// splitmix64 (Steele, Lea & Flood 2014), whose outputs of nearby inputs are uncorrelated.
#include <cstdint>
#include <string>

namespace dg::util {

inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The seed of drone `id`'s stream `salt` (0: vehicle, 1: LiDAR, …) under `seed`: the same whatever
// order the drones join in. splitmix64 at the (4 id + salt)-th point of its sequence from `seed`.
inline std::uint64_t stream_seed(std::uint64_t seed, int id, std::uint64_t salt) {
  return splitmix64(seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(id) * 4 + salt));
}
inline constexpr std::uint64_t kVehicleStream = 0, kLidarStream = 1, kLateStream = 2, kDisturbanceStream = 3;
// The seed of the swarm's stream `salt` under `seed`, one for all drones: stream_seed's at id -1,
// which no drone has.
inline std::uint64_t swarm_stream_seed(std::uint64_t seed, std::uint64_t salt) { return stream_seed(seed, -1, salt); }

// The seeds first..last, both included: what `dg-bench --seeds` flies.
struct SeedRange {
  std::uint64_t first = 0, last = 0;
  std::uint64_t count() const { return last - first + 1; }
};
// "A-B" (A <= B) or "N" for N-N, in decimal digits and nothing else, with at most
// limits::kMaxBenchRuns seeds. Throws std::invalid_argument saying what is wrong with `text`.
SeedRange parse_seed_range(const std::string& text);
// "1001-1030", or "7" for one seed.
std::string to_string(const SeedRange& seeds);

}  // namespace dg::util
