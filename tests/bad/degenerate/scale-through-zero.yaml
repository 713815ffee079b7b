keyray: 1
render: {resolution: [8, 8], frames: [1, 9], spp: 1}
camera: {position: [0, 0, -5], look_at: [0, 0, 0]}
objects:
  - {name: ball, shape: {type: sphere}, scale: {keys: [[1, 1], [9, -1]]}}
