# Who may write and read what on the swarm's DDS domain (docs/security.md). dg-keys turns a role
# into one participant's signed permissions. Every topic not listed is denied.
#
# partition: own  the drone's own partition, agent/<id>; the role is enrolled with --id
#            any  every drone's partition (a reader of all drones, or dg-sim flying any of them)
#            (none) the topic is not per drone and travels in the default partition
roles:
  drone:  # dg-agent of one drone
    publish:
      - {topic: dg/agent/trajectory, partition: own}
      - {topic: dg/swarm/cloud}
    subscribe:
      - {topic: dg/agent/odom, partition: own}
      - {topic: dg/agent/scan, partition: own}
      - {topic: dg/agent/trajectory, partition: any}
      - {topic: dg/formation/assignment}
      - {topic: dg/guidance/dvs}
      - {topic: dg/swarm/event}
  ground:  # dg-mapper, dg-paas, dg-guidance
    publish:
      - {topic: dg/map/occupancy}
      - {topic: dg/formation/assignment}
      - {topic: dg/guidance/dvs}
      # dg-paas announces the LEAVE of a drone whose planner went silent
      - {topic: dg/swarm/event}
    subscribe:
      - {topic: dg/swarm/cloud}
      - {topic: dg/agent/trajectory, partition: any}
      - {topic: dg/swarm/event}
      - {topic: dg/formation/shape}
      - {topic: dg/formation/assignment}
      - {topic: dg/guidance/dvs}
      - {topic: dg/mission/goal}
      - {topic: dg/map/occupancy}
  operator:  # dg-ctl: the mission's shape, start, goal and events
    publish:
      - {topic: dg/formation/shape}
      - {topic: dg/swarm/event}
      - {topic: dg/mission/goal}
    subscribe:
      - {topic: dg/swarm/event}
  recorder:  # dg-record, dg-viz, dg-ros2: hear everything, say nothing
    subscribe:
      - {topic: dg/agent/odom, partition: any}
      - {topic: dg/agent/scan, partition: any}
      - {topic: dg/sim/truth, partition: any}
      - {topic: dg/agent/trajectory, partition: any}
      - {topic: dg/swarm/cloud}
      - {topic: dg/map/occupancy}
      - {topic: dg/swarm/event}
      - {topic: dg/formation/shape}
      - {topic: dg/formation/assignment}
      - {topic: dg/guidance/dvs}
      - {topic: dg/mission/goal}
  latency:  # dg-latency --secure: its pinger and its echo
    publish:
      - {topic: dg/latency/ping}
      - {topic: dg/latency/pong}
    subscribe:
      - {topic: dg/latency/ping}
      - {topic: dg/latency/pong}
  sim:  # dg-sim: the vehicles of the drones it flies, any of them
    publish:
      - {topic: dg/agent/odom, partition: any}
      - {topic: dg/agent/scan, partition: any}
      - {topic: dg/sim/truth, partition: any}
    subscribe:
      - {topic: dg/agent/odom, partition: any}
      - {topic: dg/agent/trajectory, partition: any}
      - {topic: dg/swarm/event}
      # the drones dg-paas assigned it: one that never joined here means it missed the JOIN
      - {topic: dg/formation/assignment}
