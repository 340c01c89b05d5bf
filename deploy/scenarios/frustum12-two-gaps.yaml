# Paper V-C: a two-layer frustum of 12 (8 below, 4 above) through two gap walls whose openings are
# offset in y; +2 before the first gap, then one agent of the upper layer leaves after it.
# Slots are numbered layer by layer, so ids 8-11 start in the upper layer. The start centre and the
# goal are the swarm's centroid (decisions.md D44), set so that the layers fly at 1.5 and 2.5 m:
# 8 below and 4 above average 1.833 m at the start, 9 below and 4 above 1.808 m at the goal.
name: frustum12-two-gaps
seed: 3
time_scale: 1.0
agents: {count: 12, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-10, 0, 1.8333], formation: frustum, width: 3.0}}
formation: {shape: frustum, h: 1.5}
world:
  bounds: [[-14, -8, 0], [18, 8, 4]]
  obstacles:
    - {type: gap_wall, x: -2.0, width: 2.4, thickness: 0.4, center_y: 1.0}
    - {type: gap_wall, x: 6.0, width: 2.4, thickness: 0.4, center_y: -1.0}
goal: [14, 0, 1.8077]
events:
  - {t: 1.0, join: [{id: 12, at: [-11, 4, 1.5]}, {id: 13, at: [-11, -4, 2.5]}]}
  - {t: 8.0, leave: [9]}
limits: {time: 40}
