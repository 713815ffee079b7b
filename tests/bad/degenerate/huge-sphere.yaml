keyray: 1
render: {resolution: [8, 8], frames: [1, 1], spp: 1}
camera: {position: [0, 0, -5], look_at: [0, 0, 0]}
objects:
  - {name: world, shape: {type: sphere, radius: 1e19}}
  - {name: speck, shape: {type: sphere, radius: 1e-9}}
