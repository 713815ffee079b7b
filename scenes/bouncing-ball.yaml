# A ball that rises and falls while it turns and changes colour: the format's worked example.
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 96]
  fps: 24
  spp: 16
  max_bounces: 4
  seed: 0
  output: ../output/bouncing-ball/frame_####.png
camera:
  position: {interpolation: catmull-rom, keys: [[1, [0, 1.5, -6]], [96, [6, 1.5, 0]]]}
  look_at: [0, 0.5, 0]
  up: [0, 1, 0]
  fov: 40
environment: {color: [0.05, 0.05, 0.08]}
materials:
  red: {type: diffuse, color: [0.8, 0.1, 0.1]}
  floor: {type: diffuse, color: "#b0b0b0"}
lights:
  - {name: key, type: point, position: [3, 5, -3], color: [1, 1, 1], intensity: 60}
objects:
  - name: ball
    shape: {type: sphere, radius: 0.5}
    material: red
    position:
      interpolation: natural
      extrapolate: hold
      keys:
        - {frame: 1, value: [0, 0.5, 0]}
        - {frame: 48, value: [0, 2.5, 0], interpolation: ease}
        - {frame: 96, value: [0, 0.5, 0]}
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [97, [0, 360, 0]]]}   # Euler degrees
    scale: 1
    color: {interpolation: linear, keys: [[1, [0.8, 0.1, 0.1]], [96, [0.1, 0.1, 0.8]]]}
  - name: ground
    shape: {type: plane, size: [20, 20]}
    material: floor
