keyray: 1
objects:
  - {name: model, shape: {type: mesh, file: unreadable.obj}}
