#pragma once
// A process killed with SIGKILL cannot remove its shared-memory files: a test that kills one holds
// a ShmCleanup, which removes at its end the Fast DDS files of the test's domain ($DG_DOMAIN) that
// appeared meanwhile and that nobody holds any more.
#include <cstdlib>
#include <set>
#include <string>

#include "util/shm.hpp"

namespace dg::test {

struct ShmCleanup {
  // kAlsoOurs: also what this test process still maps. Only for a test whose own participants are
  // all gone by then: Fast DDS keeps a dead peer's segment mapped until the process exits.
  enum Scope { kOthersGone, kAlsoOurs };
  explicit ShmCleanup(Scope scope = kOthersGone) : ours(scope == kAlsoOurs) {}
  ~ShmCleanup() { util::remove_stale_dds_shm(before, std::atoi(std::getenv("DG_DOMAIN")), ours); }
  std::set<std::string> before = util::dds_shm_files();
  bool ours;
};

}  // namespace dg::test
