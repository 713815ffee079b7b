# Golden case: transform motion blur (shutter 0.5, motion_steps auto): a box spinning half a turn a
# frame (blurred along arcs), a ball crossing fast, a child orbiting a turning pivot (inheriting its
# motion), a static ball (sharp), and a colour changing inside the shutter (blended).
keyray: 1
render: {resolution: [80, 48], frames: [1, 2], fps: 24, spp: 16, max_bounces: 2, seed: 3, shutter: 0.5}
camera: {position: [0, 2, -5], look_at: [0, 0.4, 0], fov: 45}
environment: {color: [0.2, 0.22, 0.25]}
lights: [{name: key, type: point, position: [2, 5, -3], intensity: 40}]
objects:
  - {name: spinner, shape: {type: box, size: [1.2, 0.3, 0.3]}, position: [-1.2, 0.6, 0], color: [0.9, 0.5, 0.1],
     rotation: {keys: [[1, [0, 0, 0]], [3, [0, 0, 360]]]}}
  - {name: runner, shape: {type: sphere, radius: 0.25}, color: [0.2, 0.5, 0.9],
     position: {keys: [[1, [-1, 0.25, -1]], [3, [2, 0.25, -1]]]}}
  - name: pivot
    position: [1.2, 0.5, 0.5]
    rotation: {keys: [[1, [0, 0, 0]], [3, [0, 120, 0]]]}
  - {name: moon, parent: pivot, shape: {type: sphere, radius: 0.2}, position: [0.7, 0, 0], color: [0.9, 0.9, 0.8]}
  - {name: still, shape: {type: sphere, radius: 0.3}, position: [0, 0.3, 1], color: {keys: [[1, [0.9, 0.1, 0.1]], [3, [0.1, 0.9, 0.1]]]}}
  - {name: floor, shape: {type: plane, size: 20}}
