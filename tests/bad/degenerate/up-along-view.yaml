keyray: 1
render: {resolution: [8, 8], frames: [1, 3], spp: 1}
camera: {position: [0, 5, 0], look_at: [0, 0, 0], up: [0, 1, 0]}
objects:
  - {name: ball, shape: {type: sphere}}
