# Golden case: the analytic sky (Preetham) with its sun disc and ground, the sun animated from high
# noon to just above the horizon over three frames; a white sphere, a mirror sphere and a floor.
keyray: 1
render: {resolution: [96, 54], frames: [1, 3], fps: 24, spp: 16, max_bounces: 3, seed: 9}
camera: {position: [0, 1.2, -4.5], look_at: [0, 0.7, 0], fov: 50}
environment: {type: sky, turbidity: 3, sun_direction: {keys: [[1, [0.3, 1, 0.5]], [2, [0.6, 0.25, 1]], [3, [0.6, 0.03, 1]]]}}
objects:
  - {name: white, shape: {type: sphere, radius: 0.5}, position: [-0.7, 0.5, 0], material: {type: diffuse, color: [0.8, 0.8, 0.8]}}
  - {name: mirror, shape: {type: sphere, radius: 0.5}, position: [0.7, 0.5, 0], material: {type: metal, color: [0.9, 0.9, 0.9], roughness: 0}}
  - {name: floor, shape: {type: disk, radius: 5}, material: {type: diffuse, color: [0.5, 0.5, 0.5]}}
