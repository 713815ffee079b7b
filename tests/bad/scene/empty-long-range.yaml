keyray: 1
render: {frames: [1, 94967298]}
