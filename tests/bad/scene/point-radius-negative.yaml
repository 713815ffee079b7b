keyray: 1
lights:
  - {name: key, type: point, position: [0, 3, 0], intensity: 10, radius: -0.1}
