# The pbr material (glTF 2.0 metallic-roughness) over its two main numbers: a row of dielectric spheres
# (metallic 0) in front of a row of metals (metallic 1), roughness 0, 0.25, 0.5, 0.75 and 1 from left to
# right in the image, all with a gold base colour; between the rows a thin-walled transmissive sphere, and above them
# a glowing pbr sphere that both emits and reflects. Quick at its own settings.
keyray: 1
render:
  resolution: [480, 270]
  frames: [1, 1]
  spp: 32
  max_bounces: 4
  seed: 1
  output: ../output/pbr/frame_####.png
camera: {position: [0, 2.6, -6.2], look_at: [0, 0.45, 0.4], fov: 36}
environment: {type: gradient, top: [0.5, 0.6, 0.8], bottom: [0.05, 0.045, 0.04], intensity: 0.7}
materials:
  floor: {type: pbr, base_color: [0.5, 0.5, 0.5], roughness: 0.8}
lights:
  - {name: key, type: point, position: [-3, 5, -3], intensity: 60}
objects:
  - {name: dielectric-0, shape: {type: sphere, radius: 0.4}, position: [2, 0.4, -0.5], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 0, roughness: 0}}
  - {name: dielectric-25, shape: {type: sphere, radius: 0.4}, position: [1, 0.4, -0.5], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 0, roughness: 0.25}}
  - {name: dielectric-50, shape: {type: sphere, radius: 0.4}, position: [0, 0.4, -0.5], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 0, roughness: 0.5}}
  - {name: dielectric-75, shape: {type: sphere, radius: 0.4}, position: [-1, 0.4, -0.5], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 0, roughness: 0.75}}
  - {name: dielectric-100, shape: {type: sphere, radius: 0.4}, position: [-2, 0.4, -0.5], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 0, roughness: 1}}
  - {name: metal-0, shape: {type: sphere, radius: 0.4}, position: [2, 0.4, 1], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 1, roughness: 0}}
  - {name: metal-25, shape: {type: sphere, radius: 0.4}, position: [1, 0.4, 1], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 1, roughness: 0.25}}
  - {name: metal-50, shape: {type: sphere, radius: 0.4}, position: [0, 0.4, 1], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 1, roughness: 0.5}}
  - {name: metal-75, shape: {type: sphere, radius: 0.4}, position: [-1, 0.4, 1], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 1, roughness: 0.75}}
  - {name: metal-100, shape: {type: sphere, radius: 0.4}, position: [-2, 0.4, 1], material: {type: pbr, base_color: [1, 0.78, 0.34], metallic: 1, roughness: 1}}
  - {name: thin-glass, shape: {type: sphere, radius: 0.25}, position: [-0.5, 0.25, 0.25], material: {type: pbr, base_color: [0.7, 0.9, 1], roughness: 0.2, transmission: 1, ior: 1.5}}
  - {name: glow, shape: {type: sphere, radius: 0.2}, position: [0.5, 1.4, 0.25], material: {type: pbr, base_color: [0.9, 0.9, 0.9], roughness: 0.3, emission: [1, 0.5, 0.2], emission_strength: 1.5}}
  - {name: floor, shape: {type: plane, size: 20}, material: floor}
