keyray: 1
objects:
  - {name: model, shape: {type: mesh, file: mtllib-missing.obj}}
