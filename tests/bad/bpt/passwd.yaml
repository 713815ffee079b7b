keyray: 1
objects:
  - {name: pot, shape: {type: bezier_patches, file: ../../secret.txt}}
