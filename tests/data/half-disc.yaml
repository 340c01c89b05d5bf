# A half disc: its slots' centroid lies 0.42 of the radius from the centre of its circumscribed
# circle (the diameter's midpoint), 0.64 m for 8 drones: an off-centre shape (decisions.md D44).
name: half-disc
layers:
  - polygon: [[1.0000, 0.0000], [0.9659, 0.2588], [0.8660, 0.5000], [0.7071, 0.7071], [0.5000, 0.8660], [0.2588, 0.9659], [0.0000, 1.0000], [-0.2588, 0.9659], [-0.5000, 0.8660], [-0.7071, 0.7071], [-0.8660, 0.5000], [-0.9659, 0.2588], [-1.0000, 0.0000]]
