keyray: 1
objects: [{name: ball, shape: {type: sphere, radius: 1}}]
