keyray: 1
render: {resolution: [8, 8], frames: [1, 1], spp: 1}
objects:
  - {name: ball, shape: {type: sphere}}
