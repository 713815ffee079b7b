keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: {blend: [{clip: Walk, weight: {interpolation: natural, keys: [[1, 0], [2, 1], [3, 0]]}}, Run]}}
