# Variant of testbed.yaml with nominal pipe sizes written in inches: B is 6" NPS (r = 3.3125 in)
# with A, 4" NPS (r = 2.25 in), rising from it in a T-joint; C, 10" NPS (r = 5.375 in), runs
# beneath, partly occluded by B's support posts; F is a flat panel on the wall.
# World: z up, the wall faces -x; the sensor stands ~5.5 m away on -x.
format: artisan-scene
version: 1
name: testbed-nominal-pipes
description: >-
  Testbed variant with nominal pipe sizes: A 4" NPS (4.5" OD), B 6" NPS (6.625" OD), C 10" NPS
  (10.75" OD); same layout, sensor poses and wall as the testbed.
materials:
  wall: {albedo: 0.75, color: [0.85, 0.85, 0.82]}
  floor: {albedo: 0.35, color: [0.45, 0.45, 0.45]}
  pipe_grey: {albedo: 0.55, color: [0.6, 0.62, 0.65]}
  pipe_dark: {albedo: 0.3, color: [0.25, 0.3, 0.35]}
  steel: {albedo: 0.45, color: [0.5, 0.5, 0.52]}
  panel: {albedo: 0.65, color: [0.9, 0.8, 0.6]}
sensor_poses:
  - {name: front, xyz: [-5.5, 0.0, 1.4], look_at: [0.0, 0.0, 1.2]}
  - {name: left, xyz: [-4.8, -2.8, 1.6], look_at: [0.0, 0.0, 1.2]}
  - {name: right-high, xyz: [-4.9, 2.4, 2.6], look_at: [0.0, 0.0, 1.1]}
objects:
  - name: wall
    role: structure
    material: wall
    pose: {xyz: [0.6, 0.0, 1.5], z_axis: [-1, 0, 0]}
    shape: {type: plane_patch, size: [3.0, 4.4]}
  - name: floor
    role: floor
    material: floor
    pose: {xyz: [-1.5, 0.0, 0.0]}
    shape: {type: plane_patch, size: [4.2, 4.4]}
  - group: pipes
    material: pipe_grey
    role: pipe
    objects:
      - name: pipe-B
        pose: {xyz: [0.0, 0.0, 1.6], z_axis: [0, 1, 0]}
        shape: {type: cylinder, radius: {inch: 3.3125}, length: 3.2}
      - name: pipe-A
        # Rises from B's axis: the T-joint.
        pose: {xyz: [0.0, 0.4, 2.15]}
        shape: {type: cylinder, radius: {inch: 2.25}, length: 1.1}
      - name: pipe-C
        material: pipe_dark
        pose: {xyz: [0.25, 0.0, 0.55], z_axis: [0, 1, 0]}
        shape: {type: cylinder, radius: {inch: 5.375}, length: 3.6}
      - name: pipe-D
        # A small vertical line at the right: another size.
        pose: {xyz: [0.3, 1.95, 1.35]}
        shape: {type: cylinder, radius: {inch: 1.0}, length: 2.7}
  - group: supports
    role: structure
    material: steel
    objects:
      - name: post-1
        pose: {xyz: [0.0, -0.7, 0.7575]}
        shape: {type: box, size: [0.1, 0.1, 1.515]}
      - name: post-2
        pose: {xyz: [0.0, 1.0, 0.7575]}
        shape: {type: box, size: [0.1, 0.1, 1.515]}
  - name: region-F
    role: other
    material: panel
    pose: {xyz: [0.58, -1.3, 1.6]}
    shape: {type: box, size: [0.02, 0.9, 0.7]}
