keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: fuzz-timeout.ply}}
