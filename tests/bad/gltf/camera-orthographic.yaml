keyray: 1
objects:
  - {name: model, gltf: camera-orthographic.gltf}
camera: {gltf: model/Above}
