keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [Walk, {clip: Run, blend: 1.5}]}
