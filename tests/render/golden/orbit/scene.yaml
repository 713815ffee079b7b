# Golden case: the orbit rig around an object, looping (four frames of one turn, none repeated).
keyray: 1
render: {resolution: [96, 54], frames: [1, 4], fps: 8, spp: 8, max_bounces: 2, seed: 8, loop: true}
camera: {orbit: {center: statue, radius: 4, height: 1.5, start_angle: 30}, fov: 40}
environment: {type: gradient, top: [0.4, 0.5, 0.7], bottom: [0.05, 0.05, 0.05]}
lights: [{name: sun, type: directional, direction: [0.3, -1, 0.5], intensity: 2}]
objects:
  - {name: statue, shape: {type: cylinder, radius: 0.4, height: 1.6}, position: [0.5, 0.8, 0], material: {type: metal, color: [0.8, 0.7, 0.5], roughness: 0.3}}
  - {name: head, parent: statue, shape: {type: sphere, radius: 0.35}, position: [0, 1.1, 0]}
  - {name: floor, shape: {type: plane, size: 40}}
