keyray: 1
objects:
  - {name: model, shape: {type: mesh, file: index-out-of-range.obj}}
