keyray: 1
render: {shutter: {length: 0.5, placement: middle}}
