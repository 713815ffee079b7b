keyray: 1
objects:
  - {name: model, gltf: symlink-buffer.gltf}
