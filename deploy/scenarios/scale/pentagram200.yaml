# A pentagram of 200 in free space, 40 m to the goal, 10 leaving half-way: the swarm between
# processes at twice the paper's largest (dg-launch; docs/benchmarks.md, "Scale"). Not one of the
# shipped paper scenarios that dg-bench missions flies: it takes minutes of wall time.
name: pentagram200
seed: 11
time_scale: 0.15  # emulation: every agent host keeps its period on 2 cores at 0.15, one fell behind at 0.2
agents: {count: 200, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-20, 0, 2.0], formation: pentagram, width: 20.0}}
formation: {shape: pentagram, h: 1.5}
world:
  bounds: [[-40, -30, 0], [50, 30, 5]]
  obstacles: []
goal: [20, 0, 2.0]
events:
  - {t: 12.0, leave: [5, 25, 45, 65, 85, 105, 125, 145, 165, 185]}
limits: {time: 120}
