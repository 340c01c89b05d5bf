# Paper V-A: a heart of 20 through clutter; +4 then +6 early (the second is 25 % of the swarm),
# -3 then -4 late (15 %). The joiners hover beside the route, outside the forest.
name: heart20-join-leave
seed: 11
time_scale: 0.4   # emulation: 6 agent hosts keep up on 2 cores, over 5g-busy too (docs/benchmarks.md)
agents: {count: 20, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-14, 0, 1.5], formation: heart, width: 4.0}}
formation: {shape: heart, h: 1.5}
world:
  bounds: [[-20, -10, 0], [20, 10, 4]]
  obstacles:
    - {type: forest, seed: 11, count: 30, radius: [0.15, 0.3], region: [[-6, -9], [6, 9]], min_gap: 1.5}
goal: [14, 0, 1.5]
events:
  - {t: 4.0, join: [{id: 20, at: [-11, 8, 1.5]}, {id: 21, at: [-10, 8, 1.5]}, {id: 22, at: [-9, 8, 1.5]},
                    {id: 23, at: [-8, 8, 1.5]}]}
  - {t: 7.0, join: [{id: 24, at: [-12, -8, 1.5]}, {id: 25, at: [-11, -8, 1.5]}, {id: 26, at: [-10, -8, 1.5]},
                    {id: 27, at: [-9, -8, 1.5]}, {id: 28, at: [-8, -8, 1.5]}, {id: 29, at: [-7, -8, 1.5]}]}
  - {t: 22.0, leave: [2, 5, 11]}
  - {t: 26.0, leave: [0, 8, 15, 21]}
limits: {time: 60}
