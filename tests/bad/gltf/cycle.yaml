keyray: 1
objects:
  - {name: model, gltf: cycle.gltf}
