keyray: 1
objects:
  - {name: model, gltf: absolute-buffer.gltf}
