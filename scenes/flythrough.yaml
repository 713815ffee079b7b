# A flythrough of a small procedural town: 256 houses and 40 towers from two arrays, a few spheres,
# the camera on a path through the streets at constant speed, easing in and out, banking into turns.
# The sun sets over the clip (direction and colour animated) while the street lamps come up.
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 120]
  fps: 24
  spp: 12
  max_bounces: 3
  seed: 11
  output: ../output/flythrough/frame_####.png
camera:
  path:
    points:
      interpolation: catmull-rom
      keys: [[1, [-30, 16, -58]], [24, [0, 7.5, -52]], [36, [0, 4.8, -41]], [55, [0, 2.4, -12]], [75, [0, 2.4, 10]], [90, [0, 8, 32]], [105, [14, 13, 46]], [120, [30, 13, 32]]]
    ease: 0.15
    look_ahead: 6
    bank: 12
  fov: 55
environment:
  type: gradient
  top: {interpolation: ease, keys: [[1, [0.35, 0.5, 0.85]], [120, [0.12, 0.1, 0.25]]]}
  bottom: {interpolation: ease, keys: [[1, [0.55, 0.5, 0.45]], [120, [0.3, 0.12, 0.05]]]}
  intensity: 0.8
lights:
  - name: sun
    type: directional
    angle: 0.526  # Blender's default sun angle: the real sun's disc, in the towers' reflections and the penumbrae
    direction: {interpolation: ease, keys: [[1, [0.4, -1, 0.6]], [120, [0.9, -0.25, 0.3]]]}
    color: {interpolation: ease, keys: [[1, [1, 0.95, 0.85]], [120, [1, 0.55, 0.25]]]}
    intensity: {interpolation: ease, keys: [[1, 2.5], [120, 1.2]]}
  - {name: lamp-a, type: point, position: [0, 3, -20], color: [1, 0.7, 0.4], intensity: {interpolation: ease, keys: [[1, 0], [90, 25]]}}
  - {name: lamp-b, type: point, position: [0, 3, 5], color: [1, 0.7, 0.4], intensity: {interpolation: ease, keys: [[1, 0], [90, 25]]}}
materials:
  plaster: {type: diffuse, color: [0.75, 0.72, 0.66]}
  glass: {type: metal, color: [0.6, 0.7, 0.8], roughness: 0.15}
objects:
  - {name: ground, shape: {type: plane, size: 4000}, material: {color: [0.32, 0.33, 0.3]}}
  - array: {count: [16, 1, 16], spacing: [5, 0, 5], seed: 1, scale_jitter: [0, 2.5, 0],
            colors: ["#d8cbb3", "#c4b59c", "#b9c0c4", "#e0d6c8", "#a89f94"]}
    object: {name: house, shape: {type: box, size: [2.8, 1.6, 2.8]}, position: [0, 0.8, 0], material: plaster}
  # towers rise out of every third house along x and every second along z (streets stay clear)
  - array: {count: [5, 1, 8], spacing: [15, 0, 10], origin: [-32.5, 0, -37.5], seed: 2, scale_jitter: [0, 3, 0]}
    object: {name: tower, shape: {type: cylinder, radius: 0.9, height: 3}, position: [0, 1.5, 0], material: glass}
  - {name: dome, shape: {type: sphere, radius: 2}, position: [12.5, 0, 12.5], material: {type: metal, color: [0.9, 0.75, 0.4], roughness: 0.25}}
  - {name: beacon, shape: {type: sphere, radius: 0.4}, position: {interpolation: natural, keys: [[1, [0, 7, -30]], [60, [0, 9, -5]], [120, [0, 7, 20]]]},
     material: {type: emissive, color: [0.3, 0.8, 1], intensity: 8}}
  - {name: ball, shape: {type: sphere, radius: 0.8}, position: [0, 0.8, 0], material: {type: glass, ior: 1.45}}
