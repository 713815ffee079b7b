keyray: 1
render: {frames: [2147483647, 2147483647]}
