keyray: 1
objects:
  - {name: model, gltf: empty.glb}
