keyray: 1
render: {shutter: 0.5, motion_steps: 1}
