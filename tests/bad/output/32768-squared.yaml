keyray: 1
render: {resolution: [32768, 32768], frames: [1, 1], spp: 1024}
objects:
  - {name: ball, shape: {type: sphere}}
