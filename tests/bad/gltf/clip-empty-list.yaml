keyray: 1
objects:
  - name: walker
    gltf: {file: clips.gltf, animation: []}
