keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: face-counts-missing.ply}}
