keyray: 1
render: {resolution: [40000, 2]}
objects:
  - {name: ball, shape: {type: sphere}}
