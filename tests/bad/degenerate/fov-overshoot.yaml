keyray: 1
render: {resolution: [8, 8], frames: [1, 20], spp: 1}
camera:
  position: [0, 0, -5]
  look_at: [0, 0, 0]
  fov: {keys: [[1, 170], [10, 178], [20, 1]], interpolation: natural}
objects:
  - {name: ball, shape: {type: sphere}}
