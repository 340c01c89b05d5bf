# Paper V-D (real world): a diamond of 4; at t = 2.3 s the agent on the -y corner (bottom in a top
# view) leaves and the other three reform.
name: diamond4-leave
seed: 1
time_scale: 1.0
agents: {count: 4, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-4, 0, 1.5], formation: diamond4, width: 2.5}}
formation: {shape: diamond4, h: 1.5}
world:
  bounds: [[-8, -5, 0], [8, 5, 3]]
  obstacles: []
goal: [4, 0, 1.5]
events:
  - {t: 2.3, leave: [1]}
limits: {time: 20}
