# A square pyramid frustum sliced every d_z from its base (three layers at the default d_z = 1 m).
# x, y: any units; height: metres (layer heights never scale).
name: pyramid
solid:
  kind: frustum
  polygon: [[-2, -2], [2, -2], [2, 2], [-2, 2]]
  height: 2.0
  top_scale: 0.4
