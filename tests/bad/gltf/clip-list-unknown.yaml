keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: [Walk, {clip: Jog, blend: 0.5}]}
