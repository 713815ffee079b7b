keyray: 1
lights:
  - {name: key, type: point, radius: [0.1, 0.2]}
