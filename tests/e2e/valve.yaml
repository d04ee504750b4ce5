# Issue 6 composites: a 4" line (OD 11.4 cm) with a gate valve (spherical body r 12 cm, stem, hand
# wheel) 4 m from the sensor (tests/e2e/valve_test.cpp).
format: artisan-scene
version: 1
name: valve
description: A 4-inch gate valve (spherical body, flanges, stem, hand wheel) in a horizontal pipe, 4 m from the sensor.
materials:
  wall: {albedo: 0.75, color: [0.85, 0.85, 0.82]}
  steel: {albedo: 0.5, color: [0.55, 0.55, 0.6]}
sensor_poses:
  - {name: front, xyz: [0.0, 0.0, 1.2], look_at: [4.0, 0.0, 1.2]}
objects:
  - name: wall
    role: structure
    material: wall
    pose: {xyz: [6.0, 0.0, 1.5], z_axis: [-1, 0, 0]}
    shape: {type: plane_patch, size: [3.0, 6.0]}
  - name: pipe-left
    role: pipe
    material: steel
    pose: {xyz: [4.0, -0.85, 1.2], z_axis: [0, 1, 0]}
    shape: {type: cylinder, radius: 0.057, length: 1.4}
  - name: pipe-right
    role: pipe
    material: steel
    pose: {xyz: [4.0, 0.85, 1.2], z_axis: [0, 1, 0]}
    shape: {type: cylinder, radius: 0.057, length: 1.4}
  - name: valve-body
    role: valve
    material: steel
    pose: {xyz: [4.0, 0.0, 1.2]}
    shape: {type: sphere, radius: 0.12}
  - name: valve-stem
    role: valve
    material: steel
    pose: {xyz: [4.0, 0.0, 1.45]}
    shape: {type: cylinder, radius: 0.02, length: 0.3}
  - name: valve-handwheel
    role: valve
    material: steel
    pose: {xyz: [4.0, 0.0, 1.6]}
    shape: {type: torus_segment, major_radius: 0.18, minor_radius: 0.02, sweep: {deg: 360}}
