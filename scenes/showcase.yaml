# Every material and light type in one short animation: a metal ball rolls past a glass cube and an
# emissive orb, under a key light, a spot and a soft panel, with a sky gradient. The default scene of
# `make demo`.
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 48]
  fps: 24
  spp: 24
  max_bounces: 5
  seed: 1
  output: ../output/showcase/frame_####.png
camera:
  position: {interpolation: catmull-rom, keys: [[1, [-1.5, 1.6, -5]], [24, [0, 1.9, -5.4]], [48, [1.5, 1.6, -5]]]}
  look_at: [0, 0.5, 0]
  fov: 38
environment: {type: gradient, top: [0.35, 0.45, 0.7], bottom: [0.04, 0.035, 0.03], intensity: 0.6}
materials:
  chrome: {type: metal, color: [0.95, 0.93, 0.88], roughness: 0.08}
  copper: {type: metal, color: "#e8a27a", roughness: 0.35}
  glass: {type: glass, ior: 1.5, color: [0.92, 0.97, 1]}
  floor: {type: diffuse, color: [0.55, 0.55, 0.52]}
lights:
  # The key and the spot have a radius (spheres of the same intensity): BSDF rays can hit them, so the
  # caustic they make off the chrome ball onto the floor is sampled with MIS (docs/PERFORMANCE.md)
  - {name: key, type: point, position: [-3, 5, -2], intensity: 45, radius: 0.25}
  - name: spot
    type: spot
    position: [3, 4, -1]
    target: [0.5, 0, 0.5]
    angle: 22
    radius: 0.25
    color: [1, 0.85, 0.6]
    intensity: {interpolation: ease, keys: [[1, 0], [16, 80], [48, 80]]}
  - {name: panel, type: quad, position: [0, 3.5, 2], size: [3, 1], target: [0, 0, 0], color: [0.8, 0.9, 1], intensity: 3}
objects:
  - name: ball
    shape: {type: sphere, radius: 0.45}
    material: chrome
    position: {interpolation: natural, keys: [[1, [-2, 0.45, 0]], [24, [0, 0.45, -0.6]], [48, [2, 0.45, 0]]]}
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [48, [0, 0, -300]]]}
  - name: cube
    shape: {type: box, size: 0.8}
    material: glass
    position: [0.6, 0.4, 1]
    rotation: {interpolation: linear, keys: [[1, [0, 20, 0]], [48, [0, 110, 0]]]}
  - name: orb
    shape: {type: sphere, radius: 0.25}
    material: {type: emissive, color: [1, 0.55, 0.2], intensity: 6}
    position: {interpolation: bspline, keys: [[1, [-1, 1.4, 1.2]], [16, [-0.5, 1.8, 1.6]], [32, [0.2, 1.3, 1.5]], [48, [0.8, 1.6, 1.1]]]}
  - name: pillar
    shape: {type: cylinder, radius: 0.3, height: 1.6}
    material: copper
    position: [-1.4, 0.8, 1.6]
  - name: disk
    shape: {type: disk, radius: 0.6}
    material: {type: diffuse, color: "#3a6ea5"}
    position: [1.9, 0.01, 1.4]
  - {name: floor, shape: {type: plane, size: 40}, material: floor}
