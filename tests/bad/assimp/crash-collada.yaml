keyray: 1
objects:
  - {name: m, shape: {type: mesh, file: crash-collada.dae}}
