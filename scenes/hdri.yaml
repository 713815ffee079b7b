# Image-based lighting: spheres of the existing materials on a floor, lit only by an HDR environment map
# (scenes/hdri/courtyard.exr, CC0) that turns a quarter turn over the shot, seen behind them.
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 48]
  fps: 24
  spp: 32
  max_bounces: 5
  seed: 1
  output: ../output/hdri/frame_####.png
camera:
  position: {interpolation: ease, keys: [[1, [-1.2, 1.3, -5]], [48, [1.2, 1.1, -4.6]]]}
  look_at: [0, 0.5, 0]
  fov: 38
environment: {type: map, file: hdri/courtyard.exr, rotation: {keys: [[1, 0], [48, 90]]}, intensity: 1}
materials:
  chalk: {type: diffuse, color: [0.8, 0.8, 0.78]}
  copper: {type: metal, color: "#e8a27a", roughness: 0.3}
  chrome: {type: metal, color: [0.95, 0.94, 0.9], roughness: 0}
  glass: {type: glass, ior: 1.5, color: [0.95, 0.98, 1]}
  floor: {type: diffuse, color: [0.45, 0.43, 0.4]}
objects:
  - {name: chalk, shape: {type: sphere, radius: 0.5}, position: [-1.8, 0.5, 0.2], material: chalk}
  - {name: copper, shape: {type: sphere, radius: 0.5}, position: [-0.6, 0.5, 0.5], material: copper}
  - {name: chrome, shape: {type: sphere, radius: 0.5}, position: [0.6, 0.5, 0.5], material: chrome}
  - {name: glass, shape: {type: sphere, radius: 0.5}, position: [1.8, 0.5, 0.2], material: glass}
  - {name: floor, shape: {type: disk, radius: 6}, material: floor}
