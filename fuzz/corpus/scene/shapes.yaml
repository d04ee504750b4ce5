format: artisan-scene
version: 1
objects:
  - {name: b, shape: {type: box, size: [1, {cm: 20}, {mm: 300}]}}
  - {name: s, role: tank, shape: {type: sphere, radius: {ft: 1}}}
  - {name: c, role: valve, shape: {type: cone, radius_bottom: 0.2, radius_top: 0, length: 0.5}}
  - {name: m, shape: {type: mesh, path: missing.obj, scale: 2}}
