keyray: 1
render: {resolution: [8, 8], spp: 4, output: out/frame_#.png}
camera: {position: [0, 1, -5], blades: 6}
objects: [{name: ball, shape: {type: sphere, radius: 1}}]
