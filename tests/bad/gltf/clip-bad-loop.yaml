keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [Walk, {clip: Run, loop: 0}]}
