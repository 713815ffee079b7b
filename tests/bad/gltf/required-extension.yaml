keyray: 1
objects:
  - {name: model, gltf: required-extension.gltf}
