keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: {blend: [Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk, Walk]}}
