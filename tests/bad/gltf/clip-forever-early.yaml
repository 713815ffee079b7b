keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [{clip: Walk, loop: true}, Run]}
