keyray: 1
render: {light_sampler: bvh}
