# Issue 6's torus segment: two 10 cm-radius pipes joined by a 90 degree elbow (major radius
# 0.25 m) in a vertical plane facing the sensor, 5 m away (tests/e2e/elbow_test.cpp). The
# elbow's frame T: the tube's centre line runs from (R, 0, 0)_T (the top of the bend, where
# the horizontal pipe ends) to (0, R, 0)_T (where the vertical pipe starts).
format: artisan-scene
version: 1
name: elbow
description: A horizontal pipe bending down into a vertical one through a 90 degree elbow, 5 m from the sensor.
materials:
  wall: {albedo: 0.75, color: [0.85, 0.85, 0.82]}
  floor: {albedo: 0.35, color: [0.45, 0.45, 0.45]}
  steel: {albedo: 0.5, color: [0.55, 0.55, 0.6]}
sensor_poses:
  - {name: front, xyz: [0.0, 0.0, 1.8], look_at: [5.0, 0.0, 0.8]}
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
  - name: pipe-horizontal
    role: pipe
    material: steel
    pose: {xyz: [5.0, -0.3, 1.15], z_axis: [0, 1, 0]}
    shape: {type: cylinder, radius: 0.1, length: 1.2}
  - name: elbow
    role: pipe
    material: steel
    pose: {xyz: [5.0, 0.3, 0.9], rpy: [0, {deg: -90}, 0]}
    shape: {type: torus_segment, major_radius: 0.25, minor_radius: 0.1, sweep: {deg: 90}}
  - name: pipe-vertical
    role: pipe
    material: steel
    pose: {xyz: [5.0, 0.55, 0.5], z_axis: [0, 0, 1]}
    shape: {type: cylinder, radius: 0.1, length: 0.8}
