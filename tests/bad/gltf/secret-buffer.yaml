keyray: 1
objects:
  - {name: model, gltf: secret-buffer.gltf}
