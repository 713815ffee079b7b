keyray: 1
objects:
  - {name: model, gltf: camera-unknown.gltf}
camera: {gltf: model/Camera}
