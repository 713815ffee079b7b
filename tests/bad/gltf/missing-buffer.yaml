keyray: 1
objects:
  - {name: model, gltf: missing-buffer.gltf}
