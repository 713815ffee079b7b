# From noon into sunset in two seconds: the analytic sky (Preetham et al. 1999) with its sun disc,
# the sun's direction animated from high in the south-west down to the horizon while the camera drifts
# past a few objects. Quick at its own settings (about a second a frame on two cores).
keyray: 1
render:
  resolution: [480, 270]
  frames: [1, 48]
  fps: 24
  spp: 16
  max_bounces: 3
  seed: 2
  output: ../output/sky/frame_####.png
camera:
  position: {interpolation: ease, keys: [[1, [-2.5, 1.4, -6]], [48, [1.5, 1.1, -5.5]]]}
  look_at: [0, 0.7, 0]
  fov: 45
environment:
  type: sky
  turbidity: 3
  sun_direction: {interpolation: ease, keys: [[1, [0.2, 1, 0.4]], [30, [0.8, 0.25, 1]], [48, [0.9, 0.01, 1]]]}
materials:
  chalk: {type: diffuse, color: [0.8, 0.8, 0.78]}
  chrome: {type: metal, color: [0.95, 0.94, 0.9], roughness: 0.05}
  terracotta: {type: diffuse, color: [0.7, 0.35, 0.2]}
  ground: {type: diffuse, color: [0.35, 0.4, 0.3]}
objects:
  - {name: column, shape: {type: cylinder, radius: 0.3, height: 2}, position: [-1.6, 1, 0.8], material: chalk}
  - {name: ball, shape: {type: sphere, radius: 0.5}, position: [0, 0.5, 0], material: chrome}
  - {name: block, shape: {type: box, size: [0.8, 0.8, 0.8]}, position: [1.5, 0.4, 0.6], rotation: [0, 30, 0], material: terracotta}
  - {name: lawn, shape: {type: disk, radius: 30}, material: ground}
