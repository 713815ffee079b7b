keyray: 1
render: {resolution: [8, 8], frames: [1, 1], spp: 1, output: far/frame_####.png}
camera: {position: [1.9e18, 0, 0], look_at: [0, 0, 0]}
objects:
  - {name: ball, shape: {type: sphere}}
