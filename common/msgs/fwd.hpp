#pragma once
// Forward declarations of the generated message types (idl/), so that headers which only pass
// messages around need not include the generated code.
namespace dg::msg {
class Header;
class Vec3;
class Odometry;
class PointCloud;
class AgentTrajectory;
class DvsTrajectory;
class OccupancyMap;
class SwarmEvent;
class FormationShape;
class FormationAssignment;
class MissionGoal;
}  // namespace dg::msg
