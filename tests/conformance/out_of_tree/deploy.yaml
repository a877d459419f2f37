# The out-of-tree ellipsoid takes over the sphere's band of Delta (Table I: [0, 0.10]); the
# bands of the loaded primitives still tile [0, 1].
primitives: [ellipsoid, cylinder, box]
ellipsoid:
  band: [0.0, 0.1]
# Its grasps: the out-of-tree strategy beside it (a type without a default must list one).
strategies:
  ellipsoid: [ellipsoid_grasps]
