keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: {blend: [{clip: Walk, weight: {keys: [[1, 0], [2, 1]]}}, {clip: Run, weight: 0}]}}
