keyray: 1
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 179.9}
