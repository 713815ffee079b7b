keyray: 1
render: {resolution: [8, 8], spp: 4, min_spp: 16, noise_threshold: 0.05, view: filmic}
objects:
  - {shape: {type: sphere}}
