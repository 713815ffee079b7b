keyray: 1
objects:
  - {name: a, shape: {type: sphere}, position: [.nan, 0, 0]}
