keyray: 1
lights:
  - name: spot
    type: spot
    target: [0, 0, 0]
    radius: {keys: [[1, 0.1], [24, -0.05]]}
