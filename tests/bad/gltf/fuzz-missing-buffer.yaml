keyray: 1
objects:
  - {name: model, gltf: fuzz-missing-buffer.gltf}
