keyray: 1
render: {spp: 4294967296}
