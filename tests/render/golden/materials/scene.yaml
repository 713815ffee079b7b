# Golden case: every material, with an animated colour and roughness.
keyray: 1
render: {resolution: [96, 54], frames: [1, 3], fps: 24, spp: 16, max_bounces: 4, seed: 2}
camera: {position: [0, 1.2, -4], look_at: [0, 0.4, 0], fov: 40}
environment: {color: [0.1, 0.1, 0.12]}
lights:
  - {name: key, type: point, position: [-2, 4, -3], intensity: 30}
objects:
  - name: diffuse
    shape: {type: sphere, radius: 0.4}
    position: [-1.5, 0.4, 0]
    material: {type: diffuse}
    color: {keys: [[1, [0.8, 0.2, 0.1]], [3, [0.1, 0.3, 0.8]]]}
  - name: rough-metal
    shape: {type: sphere, radius: 0.4}
    position: [-0.5, 0.4, 0]
    material: {type: metal, color: [0.9, 0.7, 0.4], roughness: {keys: [[1, 0.2], [3, 0.6]]}}
  - {name: mirror, shape: {type: sphere, radius: 0.4}, position: [0.5, 0.4, 0], material: {type: metal, color: [0.95, 0.95, 0.95], roughness: 0}}
  - {name: glass, shape: {type: box, size: 0.7}, position: [1.5, 0.35, 0], rotation: {keys: [[1, [0, 0, 0]], [3, [0, 45, 0]]]}, material: {type: glass, ior: 1.5}}
  - {name: emissive, shape: {type: sphere, radius: 0.2}, position: [0, 1.4, 0.8], material: {type: emissive, color: [1, 0.6, 0.3], intensity: 4}}
  - {name: floor, shape: {type: plane, size: 20}, material: {color: [0.6, 0.6, 0.6]}}
