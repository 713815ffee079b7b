# Golden case: depth of field: a thin lens of radius 0.25 focused on the middle ball by name, with a
# hexagonal aperture; the near and far balls blur, the two bright far points show hexagons.
keyray: 1
render: {resolution: [80, 48], frames: 1, spp: 64, max_bounces: 2, seed: 2}
camera: {position: [0, 0.6, -3], look_at: mid, fov: 40, lens_radius: 0.25, focus: mid, blades: 6, blade_rotation: 15}
environment: {color: [0.05, 0.05, 0.07]}
lights: [{name: key, type: point, position: [2, 5, -3], intensity: 30}]
objects:
  - {name: near, shape: {type: sphere, radius: 0.2}, position: [-0.5, 0.3, -1.8], color: [0.9, 0.3, 0.2]}
  - {name: mid, shape: {type: sphere, radius: 0.3}, position: [0, 0.3, 0], color: [0.2, 0.8, 0.3]}
  - {name: far, shape: {type: sphere, radius: 0.4}, position: [0.8, 0.4, 4], color: [0.2, 0.4, 0.9]}
  - {name: spark1, shape: {type: sphere, radius: 0.25}, position: [-2.5, 2.2, 9], material: {type: emissive, color: [1, 0.9, 0.7], intensity: 4}}
  - {name: spark2, shape: {type: sphere, radius: 0.25}, position: [3, 1.6, 9], material: {type: emissive, color: [0.7, 0.9, 1], intensity: 4}}
  - {name: floor, shape: {type: plane, size: 20}}
