# Paper V-A, large swarm: a pentagram of 80 in free space, +10 at 17.64 s, +10 at 19.65 s,
# -12 at 35.31 s. The joiners hover beside the route where the swarm passes around then.
name: pentagram80-join-leave
seed: 5
time_scale: 0.4   # emulation: the 100 drones' hosts keep up at 0.4 on 2 cores, not at 0.5 (docs/benchmarks.md)
agents: {count: 80, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-30, 0, 2.0], formation: pentagram, width: 12.0}}
formation: {shape: pentagram, h: 1.5}
world:
  bounds: [[-45, -25, 0], [75, 25, 5]]
  obstacles: []
goal: [60, 0, 2.0]
events:
  - {t: 17.64, join: [{id: 80, at: [0, 16, 2]}, {id: 81, at: [1, 16, 2]}, {id: 82, at: [2, 16, 2]},
                      {id: 83, at: [3, 16, 2]}, {id: 84, at: [4, 16, 2]}, {id: 85, at: [5, 16, 2]},
                      {id: 86, at: [6, 16, 2]}, {id: 87, at: [7, 16, 2]}, {id: 88, at: [8, 16, 2]},
                      {id: 89, at: [9, 16, 2]}]}
  - {t: 19.65, join: [{id: 90, at: [0, -16, 2]}, {id: 91, at: [1, -16, 2]}, {id: 92, at: [2, -16, 2]},
                      {id: 93, at: [3, -16, 2]}, {id: 94, at: [4, -16, 2]}, {id: 95, at: [5, -16, 2]},
                      {id: 96, at: [6, -16, 2]}, {id: 97, at: [7, -16, 2]}, {id: 98, at: [8, -16, 2]},
                      {id: 99, at: [9, -16, 2]}]}
  - {t: 35.31, leave: [3, 9, 15, 21, 27, 33, 39, 45, 51, 57, 63, 69]}
limits: {time: 120}
