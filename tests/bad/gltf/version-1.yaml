keyray: 1
objects:
  - {name: model, gltf: version-1.gltf}
