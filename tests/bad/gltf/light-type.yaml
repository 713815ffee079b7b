keyray: 1
objects:
  - {name: model, gltf: light-type.gltf}
