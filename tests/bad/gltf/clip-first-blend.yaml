keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [{clip: Walk, blend: 0.5}, Run]}
