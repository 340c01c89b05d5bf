# A small world for the service tests: one wall across the box with a 2 m opening at y = 0.
name: gap-test
world:
  bounds: [[-10, -5, 0], [10, 5, 4]]
  obstacles:
    - {type: gap_wall, x: 0.0, width: 2.0, thickness: 0.4, center_y: 0.0}
