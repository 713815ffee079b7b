keyray: 1
render: {shutter: [0.25, -0.25]}
