# The Utah teapot on a turntable: the default scene of `make demo`, which renders it and encodes
# output/turntable.mp4. Made with `keyray turntable scenes/teapot.bpt --scene-out`, then kept as a file.
# The model turns once on a platform (seamless: frame 97 would be frame 1), lit by a
# key, a fill and a rim light; the camera frames the sphere holding the model in every turn.
keyray: 1
render: {resolution: [640, 360], frames: [1, 96], fps: 24, spp: 16, max_bounces: 4, seed: 0, loop: true,
         output: "../output/turntable/frame_####.png"}
camera: {position: [0, 4.622734, -14.338461], look_at: [0, 1.575, 0], fov: 30}
environment: {type: gradient, top: [0.55, 0.6, 0.7], bottom: [0.12, 0.11, 0.1], intensity: 0.35}
lights:
  - {name: key, type: quad, position: [-5.287267, 8.477037, -6.301119], size: [4.295065, 4.295065], target: [0, 1.575, 0], intensity: 9}
  - {name: fill, type: quad, position: [7.729467, 5.247497, -6.485793], size: [5.726754, 5.726754], target: [0, 1.575, 0], color: [0.85, 0.9, 1], intensity: 2.5}
  - {name: rim, type: quad, position: [1.527371, 7.73387, 8.662151], size: [2.863377, 2.863377], target: [0, 1.575, 0], intensity: 10}
materials:
  model: {type: diffuse, color: [0.75, 0.72, 0.68]}
  ground: {type: diffuse, color: [0.5, 0.5, 0.5]}
objects:
  - name: platform   # an empty: the turning pivot
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [97, [0, 360, 0]]]}
  - name: model
    parent: platform
    shape: {type: bezier_patches, file: "teapot.bpt", tessellation: 16}
    material: model
    rotation: [-90, 0, 0]
    position: [-0.214062, -0, -0]
  - {name: ground, shape: {type: plane, size: 7158.441897}, material: ground}
