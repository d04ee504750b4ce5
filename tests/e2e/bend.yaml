# tests/e2e/elbow.yaml's 90 degree elbow (tube radius 0.1 m, major radius 0.25 m, 5 m away)
# without its pipes: a region that is all bend, which a cylinder fits along the bend's chord
# (tests/e2e/elbow_test.cpp, Elbow.ALoneBendIsATorusNotACylinder).
format: artisan-scene
version: 1
name: bend
description: A lone 90 degree elbow, 5 m from the sensor.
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
  - name: elbow
    role: pipe
    material: steel
    pose: {xyz: [5.0, 0.3, 0.9], rpy: [0, {deg: -90}, 0]}
    shape: {type: torus_segment, major_radius: 0.25, minor_radius: 0.1, sweep: {deg: 90}}
