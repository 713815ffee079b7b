# Many lights: a street at night lit by 500 small lights, for the light tree (docs/rendering.md,
# "Choosing lights"). 200 lamp globes (emissive spheres) line both pavements for 150 m and 300 emissive
# windows (some lit warm, some cold, some nearly dark) cover the two facades; a dim night sky is the
# one infinite light. From any point only a few lights matter: the tree picks them, uniform selection
# mostly picks lamps a hundred metres away or windows facing the other way.
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 1]
  spp: 16
  max_bounces: 3
  seed: 3
  output: ../output/many-lights/frame_####.png
camera:
  position: [-2.5, 1.7, -6]
  look_at: [1, 2.2, 20]
  fov: 50
environment: {type: gradient, top: [0.02, 0.03, 0.08], bottom: [0.01, 0.01, 0.015], intensity: 1}
materials:
  asphalt: {type: diffuse, color: [0.18, 0.18, 0.19]}
  wall: {type: diffuse, color: [0.55, 0.5, 0.45]}
  lamp: {type: emissive, color: [1, 0.75, 0.45], intensity: 150}
  window: {type: emissive, color: [1, 1, 1], intensity: 6}
objects:
  - {name: street, shape: {type: plane, size: [40, 200]}, position: [0, 0, 70], material: asphalt}
  - {name: west-block, shape: {type: box, size: [2, 14, 160]}, position: [-9, 7, 75], material: wall}
  - {name: east-block, shape: {type: box, size: [2, 14, 160]}, position: [9, 7, 75], material: wall}
  # Lamp globes: two rows of 100, 1.5 m apart, 3.2 m up
  - array: {count: [2, 1, 100], spacing: [11, 0, 1.5], origin: [-5.5, 0, 0]}
    object: {name: lamp, shape: {type: sphere, radius: 0.08}, position: [0, 3.2, 0], material: lamp}
  # Windows: three floors of 50 on each facade, facing the street
  - array: {count: [1, 3, 50], spacing: [1, 3.5, 3], origin: [0, 0, 1], seed: 4,
            colors: ["#ffd9a0", "#ffe8c0", "#c8d8ff", "#ffb870", "#202020", "#080808"]}
    object: {name: west-window, shape: {type: plane, size: [1.2, 1.6]}, position: [-7.99, 2.2, 0], rotation: [0, 0, -90], material: window}
  - array: {count: [1, 3, 50], spacing: [1, 3.5, 3], origin: [0, 0, 2.5], seed: 5,
            colors: ["#ffd9a0", "#ffe8c0", "#c8d8ff", "#ffb870", "#202020", "#080808"]}
    object: {name: east-window, shape: {type: plane, size: [1.2, 1.6]}, position: [7.99, 2.2, 0], rotation: [0, 0, 90], material: window}
