keyray: 1
render: {resolution: [640, 360], frames: [1, 1], spp: 1000000000}
objects:
  - {name: ball, shape: {type: sphere}}
