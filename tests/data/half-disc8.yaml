# Eight drones in a half disc (half-disc.yaml), whose slot centroid is 0.64 m off its circumscribed
# circle's centre, fly 8 m in the open and must count as arrived (decisions.md D44).
name: half-disc8
seed: 1
time_scale: 1.0
agents: {count: 8, radius: 0.2, v_max: 2.0, a_max: 7.0, start: {center: [-4, 0, 1.5], formation: half-disc.yaml, width: 1.2}}
formation: {shape_file: half-disc.yaml, h: 1.5}
world:
  bounds: [[-8, -6, 0], [8, 6, 3]]
  obstacles: []
goal: [4, 0, 1.5]
limits: {time: 20}
