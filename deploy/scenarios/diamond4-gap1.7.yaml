# Paper V-D / Fig. 1(a): a diamond of 4, 3.5 m wide, through a 1.7 m gap: the formation must halve
# its width. The start formation scales x and y alike, so the drones are 1.75 m apart along the
# motion here (the paper's hand-placed start has 1 m).
name: diamond4-gap1.7
seed: 1
time_scale: 1.0
agents: {count: 4, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-7, 0, 1.5], formation: diamond4, width: 3.5}}
formation: {shape: diamond4, h: 1.5, width: 3.5}   # the paper keeps it 3.5 m wide outside the gap
world:
  bounds: [[-10, -5, 0], [10, 5, 3]]
  obstacles:
    - {type: gap_wall, x: 0.0, width: 1.7, thickness: 0.4, center_y: 0.0}
goal: [7, 0, 1.5]
limits: {time: 30}
