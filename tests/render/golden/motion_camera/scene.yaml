# Golden case: camera motion blur: the camera sweeps sideways and turns (shutter [-0.25, 0.25]); the
# scene is still, so everything blurs with the camera's motion.
keyray: 1
render: {resolution: [80, 48], frames: [1, 2], fps: 24, spp: 16, max_bounces: 2, seed: 4, shutter: [-0.25, 0.25]}
camera:
  position: {keys: [[1, [-1.5, 1.5, -5]], [3, [1.5, 1.5, -5]]]}
  look_at: {keys: [[1, [-0.5, 0.4, 0]], [3, [0.5, 0.4, 0]]]}
  fov: 45
environment: {color: [0.2, 0.22, 0.25]}
lights: [{name: key, type: point, position: [2, 5, -3], intensity: 40}]
objects:
  - {name: a, shape: {type: box, size: 0.5}, position: [-1, 0.25, 0], color: [0.9, 0.5, 0.1]}
  - {name: b, shape: {type: sphere, radius: 0.3}, position: [0, 0.3, 0], color: [0.2, 0.5, 0.9]}
  - {name: c, shape: {type: cylinder, radius: 0.2, height: 0.8}, position: [1, 0.4, 0], color: [0.9, 0.9, 0.8]}
  - {name: floor, shape: {type: plane, size: 20}}
