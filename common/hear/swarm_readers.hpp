#pragma once
// The readers with which a process that measures a mission heard over DDS (dg-record, dg-viz) feeds
// its runner::SwarmIntake: dg-sim's truth and the drones' odometry, the DVS, the assignments and the
// events, each stamped on arrival with the participant's mission clock. The swarm map is the
// process's own business (dg-record keeps every one, dg-viz the latest).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dds/node.hpp"
#include "msgs/fwd.hpp"
#include "runner/intake.hpp"

namespace dg::hear {

// The drones' states alone: dg-sim's truth and their odometry, of `drones` (empty: all).
class StateReaders {
 public:
  StateReaders(dds::Participant& node, runner::SwarmIntake& intake, const std::vector<int>& drones = {},
               std::function<void()> on_odometry = {});
  ~StateReaders();
  std::unique_ptr<dds::Reader<msg::Odometry>> truth, odometry;
};

class SwarmReaders {
 public:
  // node and intake must outlive the readers. on_odometry runs on the DDS thread after each
  // odometry or truth sample is handed over.
  SwarmReaders(dds::Participant& node, runner::SwarmIntake& intake, std::function<void()> on_odometry = {});
  ~SwarmReaders();

  // The invalid samples each reader dropped, by topic (truth, odometry, dvs, assignments, events)
  // and reason (msgs::name(Invalid)).
  std::map<std::string, std::map<std::string, std::uint64_t>> dropped() const;

 private:
  StateReaders states_;
  std::unique_ptr<dds::Reader<msg::DvsTrajectory>> dvs_;
  std::unique_ptr<dds::Reader<msg::FormationAssignment>> assignments_;
  std::unique_ptr<dds::Reader<msg::SwarmEvent>> events_;
};

}  // namespace dg::hear
