keyray: 1
render: {view: filmc}
