format: artisan-scene
version: 1
name: small
materials:
  grey: {albedo: 0.5, color: [0.5, 0.5, 0.5]}
sensor_poses:
  - {name: front, xyz: [-5, 0, 1.4], look_at: [0, 0, 1.2]}
  - {name: high, xyz: [-4, 2, 3], rpy: [0, {deg: 20}, {deg: -25}]}
objects:
  - name: wall
    role: structure
    material: grey
    pose: {xyz: [0.6, 0, 1.5], z_axis: [-1, 0, 0]}
    shape: {type: plane_patch, size: [3.0, 4.4]}
  - group: pipes
    role: pipe
    material: {albedo: 0.3}
    pose: {xyz: [0, 0, 0], rpy: [0, 0, {rad: 0.1}]}
    objects:
      - name: pipe-A
        pose: {xyz: [0, 0.4, 2.15]}
        shape: {type: cylinder, radius: {inch: 1.89}, length: 1.1, capped: false}
      - group: inner
        objects:
          - name: elbow
            shape: {type: torus_segment, major_radius: 0.3, minor_radius: 0.05, sweep: {deg: 90}}
