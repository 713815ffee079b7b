keyray: 1
objects:
  - {name: m, model: {file: wave.dae, animation: Run}}
