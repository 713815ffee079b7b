keyray: 1
objects:
  - {name: model, shape: {type: mesh, file: nan.obj}}
