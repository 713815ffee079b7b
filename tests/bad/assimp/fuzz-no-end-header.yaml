keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: fuzz-no-end-header.ply}}
