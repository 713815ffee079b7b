keyray: 1
lights:
  - {name: sun, type: directional, direction: [0.3, -1, 0.2], intensity: 3, angle: 200}
