keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: nan-vertex-binary.ply}}
