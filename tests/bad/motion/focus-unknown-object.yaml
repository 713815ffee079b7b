keyray: 1
camera: {position: [0, 1, -5], lens_radius: 0.1, focus: nothing}
objects: [{name: ball, shape: {type: sphere, radius: 1}}]
