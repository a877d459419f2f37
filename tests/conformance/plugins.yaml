# Every in-tree plugin, by name, with the sample shapes the conformance kit
# (primgrasp/testing/conformance.h) fits and grasps. Shapes are sampled as 2.5D views from the
# paper's sensor position with 2 mm spacing and 0.5 mm noise (the kit's defaults) unless given.
# Tolerances (m): grasp_distance bounds how far a grasp point g_p may lie from the bounding box
# of the visible points. A g_p on the hidden far side of the object (a box's back face, the
# far side of a cylinder) is up to the object's depth away, so each entry allows its depth.
plugins:
  - name: sphere
    kind: primitive
    samples:
      - {shape: sphere, center: [0.0, 0.0, 0.04], radius: 0.04}
      - {shape: sphere, center: [0.1, -0.05, 0.03], radius: 0.03, noise: 0.001, seed: 7}
    # g_p = s_c + s_r * y_hat or z_hat: on the visible surface; 5 mm covers the noise.
    tolerances: {grasp_distance: 0.005}
  - name: cylinder
    kind: primitive
    samples:
      - {shape: cylinder, center: [0.0, 0.0, 0.06], axis: [0, 0, 1], radius: 0.035, height: 0.12}
      - {shape: cylinder, center: [0.05, 0.0, 0.03], axis: [1, 0, 0], radius: 0.03, height: 0.15, seed: 3}
    # Grasp points may sit on the far half of the cylinder: allow one diameter (7 cm).
    tolerances: {grasp_distance: 0.07}
  - name: box
    kind: primitive
    samples:
      - {shape: box, center: [0.0, 0.0, 0.1], size: [0.06, 0.095, 0.2]}
      - {shape: box, center: [0.0, 0.0, 0.05], size: [0.05, 0.12, 0.1], yaw_deg: 30, seed: 5}
    # Face centres of hidden faces: up to the largest box extent (20 cm) from the visible part.
    tolerances: {grasp_distance: 0.2}
    # A flat box seen from above shows a single face; the box plugin fits such a patch on
    # purpose (docs/primitives-box.md), so an ok fit is allowed if model and grasps are valid.
    degenerate_may_fit: [coplanar]
  # The paper's grasp strategies, each on samples its primitive fits (the same shapes and
  # tolerances as the primitive's entry above, which runs the same strategy by default).
  - name: sphere_paper
    kind: grasp_strategy
    primitive: sphere
    samples:
      - {shape: sphere, center: [0.0, 0.0, 0.04], radius: 0.04}
    tolerances: {grasp_distance: 0.005}
  - name: cylinder_paper
    kind: grasp_strategy
    primitive: cylinder
    samples:
      - {shape: cylinder, center: [0.0, 0.0, 0.06], axis: [0, 0, 1], radius: 0.035, height: 0.12}
      - {shape: cylinder, center: [0.05, 0.0, 0.03], axis: [1, 0, 0], radius: 0.03, height: 0.15, seed: 3}
      # Wider than the gripper's 85 mm: the pinch row of Table III.
      - {shape: cylinder, center: [0.0, 0.0, 0.05], axis: [0, 0, 1], radius: 0.06, height: 0.1}
    tolerances: {grasp_distance: 0.12}
  - name: box_paper
    kind: grasp_strategy
    primitive: box
    samples:
      - {shape: box, center: [0.0, 0.0, 0.1], size: [0.06, 0.095, 0.2]}
    tolerances: {grasp_distance: 0.2}
    degenerate_may_fit: [coplanar]
  # The strategies beyond the paper on the kit's plain cylinders, which have neither a handle nor
  # an opening: every check runs, and each sample lists its group as missing with a reason
  # (tests/strategies/test_handle_and_rim.cpp runs the same checks on mugs and cups).
  - name: cylinder_handle
    kind: grasp_strategy
    primitive: cylinder
    samples:
      - {shape: cylinder, center: [0.0, 0.0, 0.06], axis: [0, 0, 1], radius: 0.035, height: 0.12}
      - {shape: cylinder, center: [0.05, 0.0, 0.03], axis: [1, 0, 0], radius: 0.03, height: 0.15, seed: 3}
    tolerances: {grasp_distance: 0.12}
    expect_grasps: false
  - name: cylinder_rim
    kind: grasp_strategy
    primitive: cylinder
    samples:
      - {shape: cylinder, center: [0.0, 0.0, 0.06], axis: [0, 0, 1], radius: 0.035, height: 0.12}
      - {shape: cylinder, center: [0.0, 0.0, 0.05], axis: [0, 0, 1], radius: 0.06, height: 0.1}
    tolerances: {grasp_distance: 0.12}
    expect_grasps: false
  # The superquadric on two of the kit's solids (a round and a square one; the fit takes
  # 50-300 ms, so two), grasped by its own strategy (no type default exists for it); the strategy
  # on a lying cylinder (the cylinder-like start). Grasp points lie where the approach meets the
  # superquadric, on the visible side or on top: one object depth (10 cm) covers the far side.
  - name: superquadric
    kind: primitive
    strategies: [superquadric_axes]
    samples:
      - {shape: ellipsoid, center: [0.0, 0.0, 0.03], semi_axes: [0.05, 0.035, 0.03], yaw_deg: 20}
      - {shape: box, center: [0.0, 0.0, 0.05], size: [0.05, 0.07, 0.1], yaw_deg: 30, seed: 5}
    tolerances: {grasp_distance: 0.1}
  - name: superquadric_axes
    kind: grasp_strategy
    primitive: superquadric
    samples:
      - {shape: cylinder, center: [0.05, 0.0, 0.03], axis: [1, 0, 0], radius: 0.03, height: 0.15, seed: 3}
    tolerances: {grasp_distance: 0.1}
  - name: parallel_gripper
    kind: robot
  - name: mico
    kind: robot
