keyray: 1
camera: {position: [0, 1, -5], aperture: 2.8}
