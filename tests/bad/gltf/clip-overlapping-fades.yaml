keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [Walk, {clip: Run, blend: 0.6}, {clip: Walk, blend: 0.6}]}
