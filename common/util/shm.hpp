#pragma once
// Fast DDS's shared-memory files in /dev/shm (fastrtps_* segments and locks, fast_datasharing_*).
// A process that is killed leaves its files behind; their names carry no owner, so "ours" are the
// files that appeared while our processes ran and that no live process holds any more. The port
// files do name their port, hence their domain (RTPS: ports 7400 + 250 d ... + 249).
#include <set>
#include <string>

namespace dg::util {

// The names (without /dev/shm/) of Fast DDS's files there now.
std::set<std::string> dds_shm_files();
// The names of the files in /dev/shm that a live process has open or mapped (one pass over /proc);
// with `but_this_one`, any live process except the caller.
std::set<std::string> shm_held(bool but_this_one = false);
// The stale files of a run on `domain`: every Fast DDS file that is not in `before` and that nobody
// holds (`but_this_one`: as shm_held), except the port files (fastrtps_port<N>…) of other domains.
std::set<std::string> stale_dds_shm(const std::set<std::string>& before, int domain, bool but_this_one = false);
// Removes them; returns the removed.
std::set<std::string> remove_stale_dds_shm(const std::set<std::string>& before, int domain, bool but_this_one = false);

}  // namespace dg::util
