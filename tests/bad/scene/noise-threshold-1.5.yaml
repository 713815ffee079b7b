keyray: 1
render: {noise_threshold: 1.5}
