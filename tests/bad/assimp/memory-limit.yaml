keyray: 1
render: {resolution: [8, 8], spp: 1, output: out/frame_#.png}
objects:
  - {name: m, shape: {type: mesh, file: big.ply}}
