keyray: 1
render: {resolution: [99999999999, 2]}
