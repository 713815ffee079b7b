keyray: 1
camera: {position: [0, 1, -5], lens_radius: 0.1, blades: 2}
