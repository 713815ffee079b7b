keyray: 1
objects:
  - {name: model, gltf: truncated.gltf}
