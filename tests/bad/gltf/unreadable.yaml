keyray: 1
objects:
  - {name: model, gltf: unreadable.gltf}
