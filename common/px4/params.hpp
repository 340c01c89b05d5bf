#pragma once
// The tuned values of dg-px4's bridge and of the emulated PX4 (the parameter file's `px4:`), apart
// from the rules so that params/params.hpp includes no message type.
#include <string>

namespace dg::px4 {

struct BridgeParams {
  double warmup_s;          // s of heartbeat and hold setpoints before offboard is asked for
  double command_retry_s;   // s between asks while PX4 is not yet armed and in offboard
  double plan_timeout_s;    // s without a new plan after which the drone holds
  double status_timeout_s;  // s without a VehicleStatus after which PX4 is taken as gone
  double clock_window_s;    // BootClock's window
};
// Why `p` cannot run ("" when it can): every value must be > 0.
std::string problem(const BridgeParams& p);

struct AutopilotParams {
  double heartbeat_window_s;  // PX4 looks at the heartbeat over this last stretch...
  double heartbeat_min_hz;    // ...and wants more than this rate in it
  double offboard_loss_s;     // COM_OF_LOSS_T
  double setpoint_span_s;     // how long one setpoint is flown before it is held
  double land_speed;          // m/s, MPC_LAND_SPEED
};
// Why `p` cannot run ("" when it can): every value must be > 0.
std::string problem(const AutopilotParams& p);

}  // namespace dg::px4
