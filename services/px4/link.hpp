#pragma once
// PX4's topics on a dg participant (docs/px4.md): one vehicle's namespace, by the names, types and
// QoS of PX4's uXRCE-DDS client (its writers best effort and transient local, its readers best
// effort and volatile). The companion side (dg-px4) reads fmu/out and writes fmu/in; the autopilot
// side (dg-sim --px4's emulated PX4, and tests) the other way; a monitor (dg-px4 --check) only reads
// fmu/out. Every sample heard is checked
// (px4/validate.hpp, px4::problem of the odometry) before its handler sees it; a refused one is
// dropped, counted and logged. Handlers run on a DDS thread. Fast DDS stays in link.cpp.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dds/node.hpp"
#include "px4/names.hpp"
#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"

namespace dg::px4_link {

enum class Side { Companion, Autopilot, Monitor };

// What a side hears; the handlers of the other side's streams are not used.
struct Handlers {
  std::function<void(const px4_msgs::msg::VehicleOdometry&)> odometry;
  std::function<void(const px4_msgs::msg::VehicleStatus&)> status;
  std::function<void(const px4_msgs::msg::TrajectorySetpoint&)> setpoint;
  std::function<void(const px4_msgs::msg::OffboardControlMode&)> heartbeat;
  std::function<void(const px4_msgs::msg::VehicleCommand&)> command;
};

class Link {
 public:
  // Throws std::invalid_argument for a bad namespace, std::runtime_error if an entity cannot be made.
  Link(dds::Participant& node, const std::string& ns, Side side, Handlers handlers);
  ~Link();
  Link(const Link&) = delete;
  Link& operator=(const Link&) = delete;

  // Each only on the side that writes the stream (std::logic_error otherwise).
  void write(const px4_msgs::msg::VehicleOdometry& m);
  void write(const px4_msgs::msg::VehicleStatus& m);
  void write(const px4_msgs::msg::TrajectorySetpoint& m);
  void write(const px4_msgs::msg::OffboardControlMode& m);
  void write(const px4_msgs::msg::VehicleCommand& m);

  // The remote endpoints matched on a stream: PX4's writers a reader has found, or its readers.
  int matched(px4::Stream s) const;
  std::uint64_t accepted(px4::Stream s) const;
  std::uint64_t dropped(px4::Stream s) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dg::px4_link
