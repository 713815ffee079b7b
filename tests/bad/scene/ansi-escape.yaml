keyray: 1
render: {spp: 4}
[31mred[0m: 1
