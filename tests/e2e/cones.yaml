# Issue 6's cone: a concentric reducer (radius 0.15 -> 0.08 m over 0.4 m) between two pipes, 5 m
# from the sensor, in front of a wall (tests/e2e/cones_test.cpp).
format: artisan-scene
version: 1
name: cones
description: A reducer between a 30 cm and a 16 cm pipe in front of a wall, 5 m from the sensor.
materials:
  wall: {albedo: 0.75, color: [0.85, 0.85, 0.82]}
  floor: {albedo: 0.35, color: [0.45, 0.45, 0.45]}
  steel: {albedo: 0.5, color: [0.55, 0.55, 0.6]}
sensor_poses:
  - {name: front, xyz: [0.0, 0.0, 1.8], look_at: [5.0, 0.0, 1.2]}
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
  - name: pipe-large
    role: pipe
    material: steel
    pose: {xyz: [5.0, -0.8, 1.2], z_axis: [0, 1, 0]}
    shape: {type: cylinder, radius: 0.15, length: 1.2}
  - name: reducer
    role: pipe
    material: steel
    pose: {xyz: [5.0, 0.0, 1.2], z_axis: [0, 1, 0]}
    shape: {type: cone, radius_bottom: 0.15, radius_top: 0.08, length: 0.4}
  - name: pipe-small
    role: pipe
    material: steel
    pose: {xyz: [5.0, 0.8, 1.2], z_axis: [0, 1, 0]}
    shape: {type: cylinder, radius: 0.08, length: 1.2}
