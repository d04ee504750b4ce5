# Issue 6's sphere and box: a ball (r 0.25 m) and a control box (0.6 x 0.4 x 0.5 m) on the floor
# of a small room, 5 m from the sensor (tests/e2e/shapes_test.cpp).
format: artisan-scene
version: 1
name: shapes
description: A sphere and a control box on the floor in front of a wall, 5 m from the sensor.
materials:
  wall: {albedo: 0.75, color: [0.85, 0.85, 0.82]}
  floor: {albedo: 0.35, color: [0.45, 0.45, 0.45]}
  steel: {albedo: 0.5, color: [0.55, 0.55, 0.6]}
  cabinet: {albedo: 0.6, color: [0.75, 0.7, 0.4]}
sensor_poses:
  - {name: front, xyz: [0.0, 0.0, 1.8], look_at: [5.0, 0.0, 0.5]}
  # Beside the control box, in front of the wall: its other two upright faces (multi-view fusion).
  - {name: side, xyz: [6.5, 2.5, 1.8], look_at: [5.0, 0.6, 0.25]}
objects:
  - name: wall
    role: structure
    material: wall
    pose: {xyz: [8.0, 0.0, 1.5], z_axis: [-1, 0, 0]}
    shape: {type: plane_patch, size: [3.0, 8.0]}
  - name: floor
    role: floor
    material: floor
    pose: {xyz: [5.0, 0.0, 0.0]}
    shape: {type: plane_patch, size: [8.0, 8.0]}
  - name: ball
    role: tank
    material: steel
    pose: {xyz: [5.0, -0.8, 1.0]}
    shape: {type: sphere, radius: 0.25}
  - name: control-box
    role: control_box
    material: cabinet
    pose: {xyz: [5.0, 0.6, 0.25], rpy: [0, 0, {deg: 30}]}
    shape: {type: box, size: [0.6, 0.4, 0.5]}
