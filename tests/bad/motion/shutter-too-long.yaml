keyray: 1
render: {shutter: 1.5}
