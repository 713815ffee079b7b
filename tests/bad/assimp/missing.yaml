keyray: 1
objects:
  - {name: m, model: gone.fbx}
