keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: fuzz-unknown-type.ply}}
