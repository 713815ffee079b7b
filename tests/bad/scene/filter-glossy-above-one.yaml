keyray: 1
render: {filter_glossy: 2}
