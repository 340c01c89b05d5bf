#include "hear/swarm_readers.hpp"

#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "SwarmEvent.h"
#include "msgs/convert.hpp"

namespace dg::hear {

StateReaders::StateReaders(dds::Participant& node, runner::SwarmIntake& intake, const std::vector<int>& drones,
                           std::function<void()> on_odometry) {
  const auto heard = [&intake, on_odometry](const msg::Odometry& m, bool truth) {
    intake.state(m.agent(), {m.header().stamp_ns(), {msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity())}},
                 truth);
    if (on_odometry) on_odometry();
  };
  truth = node.reader(
      dds::topic::Truth, [heard](const msg::Odometry& m) { heard(m, true); }, drones);
  odometry = node.reader(
      dds::topic::Odometry, [heard](const msg::Odometry& m) { heard(m, false); }, drones);
}

StateReaders::~StateReaders() = default;

SwarmReaders::SwarmReaders(dds::Participant& node, runner::SwarmIntake& intake, std::function<void()> on_odometry)
    : states_(node, intake, {}, std::move(on_odometry)) {
  dvs_ = node.reader(dds::topic::Dvs, [&intake](const msg::DvsTrajectory& m) { intake.dvs(msgs::from_msg(m)); });
  assignments_ = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    intake.assignment(node.clock().now_ns(), msgs::from_msg(m));
  });
  events_ = node.reader(dds::topic::SwarmEvent,
                        [&](const msg::SwarmEvent& m) { intake.event(node.clock().now_ns(), msgs::from_msg(m)); });
}

SwarmReaders::~SwarmReaders() = default;

std::map<std::string, std::map<std::string, std::uint64_t>> SwarmReaders::dropped() const {
  return {{"truth", states_.truth->dropped_by_reason()},
          {"odometry", states_.odometry->dropped_by_reason()},
          {"dvs", dvs_->dropped_by_reason()},
          {"assignments", assignments_->dropped_by_reason()},
          {"events", events_->dropped_by_reason()}};
}

}  // namespace dg::hear
