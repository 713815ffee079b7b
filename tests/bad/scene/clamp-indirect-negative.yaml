keyray: 1
render: {clamp_indirect: -10}
