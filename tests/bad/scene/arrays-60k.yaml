keyray: 1
objects:
  - array: {count: [100, 300, 1]}
    object: {name: a, shape: {type: sphere, radius: 0.1}}
  - array: {count: [100, 300, 1]}
    object: {name: b, shape: {type: sphere, radius: 0.1}}
