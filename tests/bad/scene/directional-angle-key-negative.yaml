keyray: 1
lights:
  - name: sun
    type: directional
    angle: {keys: [[1, 0.5], [24, -1]]}
