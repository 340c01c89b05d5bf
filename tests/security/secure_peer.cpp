// secure-peer KIND [DRONE [SAMPLES]]: writes SAMPLES (default 40) samples, one each 50 ms, of KIND
// (event, trajectory) as the participant $DG_KEYSTORE and $DG_IDENTITY make it (plain without
// them); a trajectory speaks for DRONE. Exits 3 when Fast DDS refuses the participant or the
// writer (or on a bad argument): the tests' other side, and the writer of security.md's reproducer.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "dds/node.hpp"
#include "dds/samples.hpp"

int main(int argc, char** argv) {
  const std::string kind = argc > 1 ? argv[1] : "";
  try {
    const int drone = argc > 2 ? std::stoi(argv[2]) : 0;
    const int samples = argc > 3 ? std::stoi(argv[3]) : 40;
    dg::dds::Participant node({"secure-peer", dg::msg::SENDER_TEST});
    const auto pause = [] { std::this_thread::sleep_for(std::chrono::milliseconds(50)); };
    if (kind == "event") {
      auto out = node.writer(dg::dds::topic::SwarmEvent);
      for (int k = 0; k < samples; ++k, pause()) {
        auto m = dg::test::join_event(k);
        out->write(m);
      }
    } else if (kind == "trajectory") {
      auto out = node.writer(dg::dds::topic::AgentTrajectory, drone);
      for (int k = 0; k < samples; ++k, pause()) {
        auto m = dg::test::agent_trajectory(k);
        m.agent(drone);
        out->write(m);
      }
    } else {
      std::fprintf(stderr, "usage: secure-peer event|trajectory [DRONE [SAMPLES]]\n");
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "secure-peer: %s\n", e.what());
    return 3;
  }
  return 0;
}
