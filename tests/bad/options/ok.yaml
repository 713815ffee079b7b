keyray: 1
render: {resolution: [8, 8], spp: 4, output: out/frame_#.png}
objects: [{name: ball, shape: {type: sphere, radius: 1}}]
