keyray: 1
render: {resolution: [8, 8], frames: [1, 3], spp: 1, output: far/frame_####.png}
camera:
  position: {keys: [[1, [0, 0, -5]], [2, [0, 0, -1e18]]], extrapolate: linear}
  look_at: [0, 0, 0]
objects:
  - {name: ball, shape: {type: sphere}}
