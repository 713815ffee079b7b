# Golden case: deformation blur: Khronos' AnimatedMorphCube (CC-BY 4.0, tests/scene/data/gltf/) whose two
# morph targets tilt and thin its top, played fast (fps 1: a frame is 40 % of its 2.5 s clip) with a
# full-frame shutter (shutter: 1, motion_steps: auto); the floor and the cube's still edges stay sharp.
keyray: 1
render: {resolution: [80, 48], frames: [2, 3], fps: 1, spp: 16, max_bounces: 2, seed: 7, shutter: 1}
camera: {position: [2, 2.5, -9], look_at: [0, 0.9, 0], fov: 22}
environment: {color: [0.2, 0.22, 0.25]}
lights: [{name: key, type: point, position: [2, 5, -3], intensity: 40}]
objects:
  - {name: morph, gltf: ../../../scene/data/gltf/AnimatedMorphCube/AnimatedMorphCube.glb, position: [0, 1, 0]}
  - {name: floor, shape: {type: plane, size: 20}}
