keyray: 1
objects:
  - {name: model, gltf: nan-translation.gltf}
