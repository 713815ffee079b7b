keyray: 1
render: {frames: [1, 4294967298]}
