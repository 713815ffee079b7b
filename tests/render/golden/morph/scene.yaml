# Golden case: morph targets. Khronos' AnimatedMorphCube (CC BY 4.0, tests/scene/data/gltf/) at 0 s (the
# plain cube) and 2 s (weights 0.81 and 0.19 of its two targets: the top pulled up and thinned).
keyray: 1
render: {resolution: [96, 96], frames: [1, 2], fps: 0.5, spp: 4, max_bounces: 2, seed: 3}
camera: {position: [3.5, 2.5, 4.5], look_at: [0, 0.4, 0], fov: 40}
environment: {type: constant, color: [0.35, 0.37, 0.4]}
lights:
  - {name: sun, type: directional, direction: [-1, -2, -0.5], intensity: 3}
objects:
  - {name: cube, gltf: ../../../scene/data/gltf/AnimatedMorphCube/AnimatedMorphCube.glb}
