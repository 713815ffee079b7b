keyray: 1
render: {sampler: sobol}
