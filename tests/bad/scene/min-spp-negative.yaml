keyray: 1
render: {min_spp: -1}
