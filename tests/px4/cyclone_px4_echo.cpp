// cyclone-px4-echo DOMAIN SECONDS NAMESPACE: subscribes with Cyclone DDS, a second vendor, to one
// vehicle's PX4 topics by the names, type names and reader QoS of PX4's uXRCE-DDS client (best
// effort, volatile), and prints for SECONDS one line per sample and per writer it discovers: what
// dg-px4 writes to PX4 (fmu/in) and what the emulated PX4 writes (fmu/out). test_px4_wire reads it.
// A best-effort reader still matches a reliable or partitioned writer: what matters is that the
// bridge's writers match these.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"
#include "support/cyclone_echo.hpp"

namespace {

void print_setpoint(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_TrajectorySetpoint*>(sample);
  std::printf("setpoint t=%llu x=%.4f y=%.4f z=%.4f vx=%.4f vy=%.4f vz=%.4f ax=%.4f jx=%.4f yaw=%.4f yawspeed=%.4f\n",
              static_cast<unsigned long long>(m.timestamp), m.position[0], m.position[1], m.position[2], m.velocity[0],
              m.velocity[1], m.velocity[2], m.acceleration[0], m.jerk[0], m.yaw, m.yawspeed);
}

void print_heartbeat(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_OffboardControlMode*>(sample);
  std::printf("heartbeat t=%llu position=%d velocity=%d acceleration=%d attitude=%d body_rate=%d\n",
              static_cast<unsigned long long>(m.timestamp), m.position, m.velocity, m.acceleration, m.attitude,
              m.body_rate);
}

void print_command(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleCommand*>(sample);
  std::printf(
      "command command=%u param1=%.1f param2=%.1f param3=%.1f target_system=%u target_component=%u external=%d\n",
      m.command, m.param1, m.param2, m.param3, m.target_system, m.target_component, m.from_external);
}

void print_odometry(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleOdometry*>(sample);
  std::printf("odometry frame=%u velocity_frame=%u x=%.4f y=%.4f z=%.4f qw=%.4f qz=%.4f\n", m.pose_frame,
              m.velocity_frame, m.position[0], m.position[1], m.position[2], m.q[0], m.q[3]);
}

void print_status(const void* sample) {
  const auto& m = *static_cast<const px4_msgs_msg_VehicleStatus*>(sample);
  std::printf("status arming_state=%u nav_state=%u failsafe=%d system_id=%u\n", m.arming_state, m.nav_state, m.failsafe,
              m.system_id);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cyclone-px4-echo DOMAIN SECONDS NAMESPACE\n");
    return 2;
  }
  dg::test::CycloneEcho echo("cyclone-px4-echo", std::atoi(argv[1]));
  const std::string fmu = "rt/" + std::string(argv[3]) + "/fmu/";
  echo.subscribe(px4_msgs_msg_TrajectorySetpoint_desc, "px4_msgs::msg::dds_::TrajectorySetpoint_",
                 fmu + "in/trajectory_setpoint", false, print_setpoint);
  echo.subscribe(px4_msgs_msg_OffboardControlMode_desc, "px4_msgs::msg::dds_::OffboardControlMode_",
                 fmu + "in/offboard_control_mode", false, print_heartbeat);
  echo.subscribe(px4_msgs_msg_VehicleCommand_desc, "px4_msgs::msg::dds_::VehicleCommand_", fmu + "in/vehicle_command",
                 false, print_command);
  echo.subscribe(px4_msgs_msg_VehicleOdometry_desc, "px4_msgs::msg::dds_::VehicleOdometry_",
                 fmu + "out/vehicle_odometry", false, print_odometry);
  echo.subscribe(px4_msgs_msg_VehicleStatus_desc, "px4_msgs::msg::dds_::VehicleStatus_", fmu + "out/vehicle_status_v1",
                 false, print_status);
  echo.run(std::atof(argv[2]));
  return 0;
}
