keyray: 1
objects:
  - {name: model, gltf: fuzz-zero-rotation.gltf}
