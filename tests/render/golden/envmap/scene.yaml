# Golden case: the map environment (scenes/hdri/studio.exr) as the only light, importance-sampled with
# MIS against the BSDFs, seen directly behind the objects; its rotation animated (0 to 120 degrees)
# over three frames. Diffuse, rough metal, mirror and glass spheres on a diffuse floor.
keyray: 1
render: {resolution: [96, 64], frames: [1, 3], fps: 24, spp: 16, max_bounces: 4, seed: 5}
camera: {position: [0, 1.2, -4.2], look_at: [0, 0.45, 0], fov: 42}
environment: {type: map, file: ../../../../scenes/hdri/studio.exr, rotation: {keys: [[1, 0], [3, 120]]}, intensity: 1.5}
objects:
  - {name: chalk, shape: {type: sphere, radius: 0.45}, position: [-1.5, 0.45, 0], material: {type: diffuse, color: [0.8, 0.8, 0.8]}}
  - {name: copper, shape: {type: sphere, radius: 0.45}, position: [-0.5, 0.45, 0.3], material: {type: metal, color: "#e8a27a", roughness: 0.3}}
  - {name: mirror, shape: {type: sphere, radius: 0.45}, position: [0.5, 0.45, 0.3], material: {type: metal, color: [0.95, 0.95, 0.95], roughness: 0}}
  - {name: glass, shape: {type: sphere, radius: 0.45}, position: [1.5, 0.45, 0], material: {type: glass, ior: 1.5}}
  - {name: floor, shape: {type: plane, size: 12}, material: {type: diffuse, color: [0.4, 0.4, 0.4]}}
