keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: {blend: [{clip: Walk, weight: -0.5}, Run]}}
