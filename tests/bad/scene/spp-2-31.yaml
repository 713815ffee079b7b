keyray: 1
render: {spp: 2147483648}
