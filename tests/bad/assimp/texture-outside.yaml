keyray: 1
objects:
  - {name: m, model: texture-outside.dae}
