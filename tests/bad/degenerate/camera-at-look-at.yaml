keyray: 1
render: {resolution: [8, 8], frames: [1, 5], spp: 1}
camera:
  position: {keys: [[1, [0, 0, -5]], [5, [0, 0, 5]]]}
  look_at: [0, 0, 0]
objects:
  - {name: ball, shape: {type: sphere, radius: 0.1}, position: [2, 0, 0]}
