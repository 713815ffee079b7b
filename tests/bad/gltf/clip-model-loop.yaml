keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, loop: true, animation: [Walk, Run]}
