keyray: 1
render: {resolution: [8, 8], frames: [1, 1], spp: 1, output: bright/frame_####.exr}
camera: {position: [0, 0, -3], look_at: [0, 0, 0]}
materials:
  lamp: {type: emissive, intensity: 1e5}
objects:
  - {name: bulb, shape: {type: sphere}, material: lamp}
