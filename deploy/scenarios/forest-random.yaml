# A hexagon of 7 through a seeded random forest between start and goal.
name: forest-random
seed: 3
time_scale: 1.0
agents: {count: 7, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-14, 0, 1.5], formation: hexagon, width: 2.5}}
formation: {shape: hexagon, h: 1.5}
world:
  bounds: [[-20, -10, 0], [20, 10, 4]]
  obstacles:
    - {type: forest, seed: 3, count: 60, radius: [0.15, 0.35], region: [[-8, -9], [8, 9]], min_gap: 1.2}
goal: [14, 0, 1.5]
limits: {time: 60}
