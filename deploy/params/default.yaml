# deformguide's parameters: every tuned constant of the swarm, with the values that ship.
# Every process and tool reads these (compiled in); --params FILE and a scenario's `params:` section
# override any subset of the keys. `dg-run SCENARIO --print-params` prints what a run would fly, and
# every run folder keeps it as params.yaml. Keys: docs/design.md §6.4.

# PAAS (dg-paas and the runner): partitioning and assignment of the shape for the current count.
paas:
  # A drone whose planner sent nothing for this long (mission s) leaves: six missed plans at 5 Hz,
  # so the LEAVE goes out within 1.5 s of a kill. At 1 s a loaded ctest run once took three healthy
  # drones as gone.
  silent_s: 1.25
  # A joiner that has sent no plan this long after its JOIN (mission s) leaves: it never came up.
  # dg-launch's hosts are up before the start JOIN; over 5g-busy a first plan took up to 1.6 s.
  unheard_s: 5
  # A joiner gets its slot once its planner is heard; the assignment after a JOIN waits up to this
  # long (mission s) for the joiners' first plans, then goes without those still unheard. Locally a
  # first plan comes within 0.2 s; over 5g-busy it took up to 1.6 s.
  admit_s: 2
  # Reference scale of the slot offsets (any value > 0: the DVS scale r does not depend on it).
  r0: 1
  # Lloyd partitioning: lattice samples per generator and the convergence rule.
  lloyd:
    samples_per_agent: 32
    min_samples: 1500
    tolerance: 1e-05
    max_iterations: 1000
# DVS guidance (dg-guidance and the runner): primitive search, then MINCO optimization.
guidance:
  rate_hz: 5
  # A plan starts this far ahead of its cycle: compute time plus link delay (dg-launch adds the link's).
  lead_s: 0.1
  # Mission s that dg-guidance hears the agents' plans with no assignment and no dg-paas matched
  # before it takes itself as cut off from dg-paas and exits (code 3) to be started again on a new
  # participant (util::PeerWatch).
  unheard_restart_s: 5
  # Slots keep r_a + margin from obstacles.
  margin: 0.1
  # m a finished plan may dip under r_a + margin and still be flown. The agents keep r_a from
  # obstacles on their own; a hold brakes in front of the gap, and braking there made the next plans
  # graze deeper (docs/decisions.md D24).
  graze_slack: 0.1
  optimizer_slack: 0.04
  spacing_slack: 0.02
  # The optimizer aims at (1 - this) v_max, a_max: sampling overshoots.
  speed_slack: 0.01
  piece_length: 1.5
  check_dt: 0.05
  # Formation feedback: the DVS slows while its slowest member lags: speed x1 up to wait_lag m of
  # lag, falling linearly to wait_floor at wait_lag + wait_span.
  wait_lag: 1
  wait_span: 2
  wait_floor: 0.1
  # From rest the DVS plans with w_T g, g = 1 + (launch_gain - 1)(1 - v / (launch_fade v_max)), on
  # its first launch only. The jerk-against-time trade that shapes a squeeze well ramps up from rest
  # in about 1 s, against 0.29 s at a_max: 0.2 s of flight time at every gap (docs/decisions.md D29).
  launch_gain: 30
  launch_fade: 0.6
  search:
    # 2 and 6 deg between the 4 deg steps: a gap centre up to 0.3 m off the line fell between two
    # primitives, and the search squeezed tighter than the gap needed (docs/decisions.md D25).
    yaw_deg: [0, -2, 2, -4, 4, -6, 6, -8, 8, -12, 12, -18, 18, -26, 26, -36, 36, -50, 50]
    pitch_deg: [0, -12, 12]
    # r / r_a; the tightest spacing-safe r is added per alpha.
    scales: [1, 0.85, 0.7]
    # alpha > 1 narrows the formation across y (x gain alpha s, y gain s / alpha), alpha < 1 along x.
    alphas: [1, 1.2, 1.45, 1.75, 2.1, 2.5, 0.85, 0.7, 0.55, 0.4]
    # m, plus horizon_per_r * r: a large DVS needs longer to reshape.
    horizon: 8
    horizon_per_r: 1
    # Least advance of the slot check along a primitive, m.
    step: 0.02
    w_d: 1
    w_o: 10
    w_e: 4
    # Keep the last primitive if its cost <= best (1 + hysteresis) + hysteresis_floor.
    hysteresis: 0.15
    hysteresis_floor: 0.02
    clearance_slack: 0.08
    spacing_slack: 0.05
    # Second tier: blocked slots an agent can step around, at most this far, for at most this
    # fraction of the slots.
    sidestep: 1
    max_sidestep_fraction: 0.34
    sidestep_spacing: 0
    sidestep_sample: 0.2
  optimizer:
    # Jerk weight per dimension (p_W x, y, z, r, alpha).
    w_energy: [1, 1, 1, 4, 4]
    w_time: 300
    samples_per_piece: 10
    w_dynamics: 1e+05
    w_bounds: 1e+06
    w_spacing: 1e+06
    w_clearance: 1e+05
    w_shape: 1000
    lbfgs:
      memory: 8
      g_epsilon: 1e-06
      past: 3
      delta: 1e-05
      max_iterations: 200
      max_linesearch: 60
      c1: 1e-04
      c2: 0.9
      cautious: 1e-06
      cost_noise: 1e-10
      min_step: 1e-20
      max_step: 1e+20
# Every drone's planner and the rules of its host (dg-agent and the runner alike).
agent:
  # Due replans per drone per mission second; a plan starts lead_s ahead of its replan.
  rate_hz: 5
  lead_s: 0.05
  # A DVS not renewed for this long is lost (fly the plan, then brake); a hosted drone whose vehicle
  # has not reported for vehicle_timeout_s is not replanned (its plans stop, and dg-paas takes it as
  # gone). Odometry comes at 50 Hz: 0.5 s is 25 samples lost in a row.
  dvs_timeout_s: 1
  vehicle_timeout_s: 0.5
  max_pending_scans: 10
  # A hosted drone dg-paas took as gone for its silence and did not take back while the host planned
  # it for this long, or no odometry from its vehicles for this long since a hosted drone joined:
  # the host is cut off, and dg-agent exits (code 3) to be started again on a new participant.
  # dg-paas takes back a drone heard again at its next plan.
  unheard_restart_s: 5
  # The same exit when nothing at all of the swarm (no event, assignment, DVS or plan) has come this
  # long since the host's start. Longer than the rest may take to start: a secured dg-launch starts
  # heart20's 17 processes 1 s apart, about 6 mission s at its time scale 0.4.
  silent_start_s: 15
  # m dg-agent adds to planner.swarm_margin. Between processes a drone hears a neighbour's new plan a
  # lead, a delivery and a solve later than in the runner: with 0.15 in all, a drone cruising 0.55 m
  # behind one that braked hard closed in to 0.24 m in heart20 runs on local. 0.3 in the runner too
  # cost heart20 3.4 s of flight time and frustum12's join 14 s (docs/decisions.md D36).
  swarm_margin_between_processes: 0.15
  # The SF baseline only: weight of its graph-Laplacian formation cost.
  w_laplacian: 1000
  planner:
    horizon: 2.5
    pieces: 5
    samples_per_piece: 12
    # Time weight.
    rho: 20
    formation_scale: 1
    # Penalty weights of J_f, J_o, J_s and of J_d's velocity and acceleration parts. J_d outweighs
    # J_f so that chasing a slot never trades the limits away.
    w_formation: 200
    w_obstacle: 1e+05
    w_swarm: 1e+05
    w_v: 10000
    w_a: 100
    # The penalties aim past the checked clearance by these, m.
    obstacle_margin: 0.15
    # m beyond 2 r_a the plans aim to keep from the other drones' plans.
    swarm_margin: 0.15
    # z semi-axis / horizontal semi-axis of the agent-agent ellipsoid.
    downwash: 2
    check_dt: 0.01
    # s of a plan the safety check covers: checking the whole horizon made drones brake hard for trees
    # 2 s ahead, into the path of the drone behind.
    check_window: 1.5
    limit_tolerance: 1.05
    # s a moving previous plan must still run to be kept instead of braking.
    keep_margin: 0.4
    # m: a plan that hits an obstacle is solved again from guesses bent this far aside, in order;
    # stop_offsets: stops optimized clear of what the straight brake hits; gentle_brakes: fractions
    # of a_max tried beside the full brake.
    detours: [1, -1, 2, -2]
    stop_offsets: [0, 0.5, -0.5]
    gentle_brakes: [0.5, 0.3333333333333333]
    lbfgs:
      memory: 8
      g_epsilon: 1e-05
      past: 3
      delta: 1e-06
      max_iterations: 200
      max_linesearch: 60
      c1: 1e-04
      c2: 0.9
      cautious: 1e-06
      cost_noise: 1e-10
      min_step: 1e-20
      max_step: 1e+20
  # The drone's own map: a window around it, log-odds occupancy, a Euclidean distance field.
  local_map:
    size: [10, 10, 4]
    resolution: 0.1
    # Distance field clamp, m. The planner's clearance penalties act within about a metre of
    # obstacles; 3 m keeps room for larger margins and makes the EDT skip far lines (dg-bench map:
    # update 10.2 ms at a 5 m clamp, 7.9 ms at 3 m).
    max_distance: 3
    # Unknown cells this close to an occupied one horizontally (0.1: its four neighbours) count as
    # occupied (docs/decisions.md). Horizontally, as the LiDAR looks within 30° of it: shading also
    # under a mapped ground made an update over open ground 1.2 ms slower (dg-bench map,
    # docs/benchmarks.md).
    unknown_margin: 0.1
    # Log-odds update per scan, OctoMap's defaults (hit 0.7, miss 0.4, clamped to [0.12, 0.97]).
    hit: 0.85
    miss: -0.41
    clamp_min: -2
    clamp_max: 3.5
  # The FoV cut an outline drone forwards for the swarm map (paper: 500 points at 10 Hz).
  forward:
    fov_deg: 120
    # m: the agent's planning horizon.
    horizon: 7
    # m, down-sampling leaf: one point per dg-mapper voxel is enough.
    voxel: 0.2
    max_points: 500
# The SF baseline's global path of the formation's centre.
global_path:
  # m beyond r_a the path keeps from obstacles.
  margin: 0.1
  # m: v_max x the planner's horizon, as far as one plan reaches, so in free space the drones fly as
  # they did toward their slots at the goal (AgentPlanner pulls a farther target in to that).
  lookahead: 5
# The swarm map (dg-mapper and the runner): OctoMap leaf size, longest ray, publications per second.
map:
  resolution: 0.2
  max_range: 10
  rate_hz: 2
# The simulated LiDAR (dg-sim and the runner).
lidar:
  # Rays per scan. A real MID360 gives ~20 000 per 0.1 s; 2000 (the scan message's cap) is enough
  # for a 0.1 m local map thanks to the non-repetitive pattern, and ten drones stay cheap to emulate.
  rays: 2000
  rate_hz: 10
  min_range: 0.1
  max_range: 40
  elevation_min_deg: -30
  elevation_max_deg: 30
  range_noise: 0.02
# The second-order tracking model (--vehicle second-order): natural frequency, damping, the
# reference's delay at the vehicle, integration step.
vehicle:
  omega: 5
  zeta: 0.9
  lag: 0.04
  # s: at omega * step = 0.01 the semi-implicit Euler's error is far below the model's own.
  step: 0.002
# The last-line filter between each plan and its second-order vehicle (safety::Guard, design.md
# §4.6): from the drone's own estimate, its neighbours' odometry and its latest scan, it keeps the
# commanded acceleration within a braking certificate of 2 (r_a + e) from every neighbour and r_a + e
# from every scan point, e = sigmas x the level's localisation error (drift and white noise per
# axis), against a gust of sigmas x the level's wind sigma.
safety:
  sigmas: 1
  gamma: 2
  # Of the mission's a_max: the braking the certificate counts on.
  brake_fraction: 0.8
  # m, and the nearest scan points each control step considers.
  range: 3
  max_points: 16
# Disturbance levels (--disturbance LEVEL, a scenario's `disturbance:` key; outdoor when neither names
# one). Each puts a tracking model on the vehicle: loop above (one airframe and autopilot everywhere)
# with white acceleration noise, gusts, a localisation error and an odometry delay on it. Which real
# set-up each stands for, the figures behind the numbers and the hover error each gives:
# docs/design.md §4.8 (measured with `dg-bench disturbance`).
#   vehicle       ideal (the plan exactly) or second-order; --vehicle overrides it
#   accel_noise   m/s^2/sqrt(Hz), white (thrust ripple, turbulence); --accel-noise overrides it
#   wind          a Gauss-Markov gust acceleration: sigma m/s^2 per axis, correlation time tau s, and
#                 the share of its variance the whole swarm feels at once
#   localisation  the estimate the planners get (odometry, scan registration): white position and
#                 velocity noise per sample, and a Gauss-Markov drift of sigma `drift` m per axis and
#                 correlation time drift_tau s, which the autopilot flies on too
#   delay         s: the odometry is the estimate of this long ago
#   margin        m the planners add to r_a (PAAS's spacing, the DVS, every drone's plan): the error
#                 budget; the metrics count collisions at r_a itself (docs/decisions.md D46)
disturbance:
  ideal:
    vehicle: ideal
    accel_noise: 0
    wind: {sigma: 0, tau: 0, shared: 0}
    localisation: {position_noise: 0, velocity_noise: 0, drift: 0, drift_tau: 0}
    delay: 0
    margin: 0
  # A motion-capture lab in still air: sub-millimetre poses 10 ms late, propwash only.
  indoor:
    vehicle: second-order
    accel_noise: 0.15
    wind: {sigma: 0, tau: 0, shared: 0}
    localisation: {position_noise: 0.001, velocity_noise: 0.01, drift: 0.002, drift_tau: 60}
    delay: 0.01
    margin: 0.02
  # Light to moderate wind (2-5 m/s gusts) on a LiDAR-inertial odometry: ~3 cm of drift a minute.
  outdoor:
    vehicle: second-order
    accel_noise: 0.3
    wind: {sigma: 0.6, tau: 2, shared: 0.5}
    localisation: {position_noise: 0.01, velocity_noise: 0.02, drift: 0.03, drift_tau: 100}
    delay: 0.02
    margin: 0.05
  # Strong, quick gusts (8-12 m/s wind), a LIO drifting twice as fast, 30 ms of delay.
  gusty:
    vehicle: second-order
    accel_noise: 0.5
    wind: {sigma: 1.5, tau: 1.5, shared: 0.5}
    localisation: {position_noise: 0.02, velocity_noise: 0.05, drift: 0.06, drift_tau: 100}
    delay: 0.03
    margin: 0.1
# A drone flown through PX4 (docs/px4.md): dg-px4's bridge, and the emulated PX4 of dg-sim --px4.
px4:
  bridge:
    # The heartbeat and a hold setpoint stream this long before offboard is asked for: PX4 wants
    # the heartbeat above 2 Hz over the last second, so a little over a second.
    warmup_s: 1.2
    # Offboard and arming are asked for again this often until the status shows them.
    command_retry_s: 0.5
    # Two of the agents' replan periods (agent.rate_hz 5): a drone whose agent stopped holds 0.4 s
    # and one tick after its last plan came, within the 0.5 s of issue 32, and one late solve
    # does not make it hold.
    plan_timeout_s: 0.4
    # PX4 publishes its status at 5 Hz or more: a second of silence is a lost link.
    status_timeout_s: 1
    # The boot clock's map is the fastest delivery of the last 5 s.
    clock_window_s: 5
  autopilot:
    # PX4's offboard entry check: the heartbeat above 2 Hz over the last second.
    heartbeat_window_s: 1
    heartbeat_min_hz: 2
    # COM_OF_LOSS_T's default.
    offboard_loss_s: 1
    # A setpoint is extrapolated this long (five of the bridge's 50 Hz ticks) before it is held.
    setpoint_span_s: 0.1
    # MPC_LAND_SPEED's default.
    land_speed: 0.7
