# Golden case: EXR output with AOVs (depth, normal, albedo), a disk and a quad.
keyray: 1
render: {resolution: [80, 48], frames: [1, 2], fps: 24, spp: 8, max_bounces: 2, seed: 6}
camera: {position: [0, 1.5, -3.5], look_at: [0, 0.3, 0], fov: 45}
environment: {color: [0.4, 0.45, 0.5]}
lights: [{name: key, type: point, position: [1, 3, -2], intensity: 15}]
objects:
  - {name: disk, shape: {type: disk, radius: 0.6}, position: [-0.7, 0.01, 0], color: [0.9, 0.3, 0.2]}
  - {name: card, shape: {type: quad, size: [0.8, 0.5]}, position: [0.6, 0.4, 0], rotation: {keys: [[1, [-70, 0, 0]], [2, [-70, 40, 0]]]}, color: [0.2, 0.8, 0.3]}
  - {name: floor, shape: {type: plane, size: 10}}
