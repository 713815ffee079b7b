# Golden case: every light type and the sky gradient, with animated intensity, colour and direction.
keyray: 1
render: {resolution: [96, 54], frames: [1, 3], fps: 24, spp: 16, max_bounces: 2, seed: 3}
camera: {position: [0, 2, -5], look_at: [0, 0.3, 0], fov: 45}
environment: {type: gradient, top: [0.2, 0.3, 0.5], bottom: [0.02, 0.02, 0.02], intensity: {keys: [[1, 0.5], [3, 1]]}}
lights:
  - {name: point, type: point, position: [-2.5, 2, -1], color: [1, 0.5, 0.5], intensity: {keys: [[1, 5], [3, 15]]}}
  - {name: spot, type: spot, position: [0, 4, 0], direction: {keys: [[1, [0.3, -1, 0]], [3, [-0.3, -1, 0.2]]]}, angle: 20, blend: 0.3, intensity: 60}
  - {name: sun, type: directional, direction: [0.5, -1, 0.8], color: [1, 0.9, 0.7], intensity: 0.8}
  - {name: panel, type: quad, position: [2, 2, 0], size: [1, 0.5], target: [0, 0, 0], intensity: 6}
  - {name: bulb, type: sphere, position: {keys: [[1, [-1, 0.8, 1]], [3, [1, 0.8, 1]]]}, radius: 0.15, color: [0.5, 0.8, 1], intensity: 20}
objects:
  - {name: ball, shape: {type: sphere, radius: 0.5}, position: [0, 0.5, 0]}
  - {name: block, shape: {type: box, size: [0.6, 1, 0.6]}, position: [-1.3, 0.5, 0.5]}
  - {name: floor, shape: {type: plane, size: 20}}
