# Golden case: a directional sun whose angle is keyed from 0 (a delta light: hard shadows, nothing for
# the mirror sphere to reflect) at frame 1 to 8 degrees at frame 2 (penumbrae widening away from the
# post and the ball, the disc seen in the mirror sphere).
keyray: 1
render: {resolution: [96, 54], frames: [1, 2], fps: 24, spp: 16, max_bounces: 2, seed: 5}
camera: {position: [0, 1.6, -4.5], look_at: [0, 0.6, 0], fov: 50}
environment: {type: gradient, top: [0.15, 0.2, 0.35], bottom: [0.05, 0.05, 0.05]}
lights:
  - {name: sun, type: directional, direction: [-0.45, -0.45, -1], color: [1, 0.95, 0.85], intensity: 2, angle: {keys: [[1, 0], [2, 8]]}}
objects:
  - {name: post, shape: {type: box, size: [0.25, 1.4, 0.25]}, position: [-0.9, 0.7, 0.4]}
  - {name: mirror, shape: {type: sphere, radius: 0.5}, position: [0.7, 0.5, 0], material: {type: metal, color: [0.9, 0.9, 0.9], roughness: 0}}
  - {name: floor, shape: {type: disk, radius: 6}, material: {type: diffuse, color: [0.5, 0.5, 0.5]}}
