# Golden case: a skinned character. Khronos' CesiumMan (CC BY 4.0, scenes/models/CesiumMan/ with its
# LICENSE.md) walking: linear blend skinning of 19 joints, its texture, at clip times 0 and 0.5 s (the
# mesh's vertices refitted in Embree between the frames).
keyray: 1
render: {resolution: [96, 96], frames: [1, 2], fps: 2, spp: 4, max_bounces: 2, seed: 3}
camera: {position: [2.6, 1.1, 1.2], look_at: [0, 0.75, 0], fov: 40}
environment: {type: constant, color: [0.35, 0.37, 0.4]}
lights:
  - {name: sun, type: directional, direction: [-1, -2, -0.5], intensity: 3}
objects:
  - {name: man, gltf: ../../../../scenes/models/CesiumMan/CesiumMan.glb}
  - {name: floor, shape: {type: plane, size: [6, 6]}, color: [0.6, 0.6, 0.6]}
