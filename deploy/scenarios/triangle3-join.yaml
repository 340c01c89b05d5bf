# Paper V-D (real world): a triangle of 3 joined by a 4th drone at t = 2 s; the formation grows.
name: triangle3-join
seed: 1
time_scale: 1.0
agents: {count: 3, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-4, 0, 1.5], formation: triangle, width: 2.0}}
formation: {shape: triangle, h: 1.5}
world:
  bounds: [[-8, -5, 0], [8, 5, 3]]
  obstacles:
    - {type: cylinder, center: [0, 3], radius: 0.3, z: [0, 3]}
    - {type: cylinder, center: [1, -3], radius: 0.3, z: [0, 3]}
goal: [4, 0, 1.5]
events:
  - {t: 2.0, join: [{id: 3, at: [-3, 3, 1.5]}]}
limits: {time: 20}
