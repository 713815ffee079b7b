# The benchmark turntable: the scene of ../shared/bench/blender_turntable.py (Blender Cycles) and
# pt_budget.cpp, in keyray's Y-up frame: Blender (x, y, z) is keyray (x, z, -y), a rotation, so the
# images are not mirrored. 15 spheres (radius 0.5) on a 5 x 3 grid, a 100 x 100 ground 0.5 below
# their centres, one point light, the grid turning once about the vertical axis.
# Blender's 2000 W point light (at Blender (3, -3, 5)) is a radiant intensity of 2000 / (4 pi) = 159.2 W/sr
# (docs/rendering.md, "Light units for Blender users", checked by the test render.blender_units). Cycles'
# light has its default 0.25 m radius (soft shadow edges); keyray's point light is a point (hard ones).
# pt_budget uses 50, as this scene did before the conversion was corrected.
keyray: 1
render: {resolution: [640, 360], frames: [1, 4], fps: 24, spp: 16, max_bounces: 2, seed: 0, loop: true,
         output: ../../output/bench/spheres_####.png}
camera: {position: [0, 1.5, 6], look_at: [0, 0.442038, 0], fov: 22.8966}   # 39.6 degrees horizontal
lights:
  - {name: key, type: point, position: [3, 5, 3], intensity: 159.2}
objects:
  - name: root                     # an empty: the turntable's pivot
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [5, [0, 360, 0]]]}
  - {name: s00, parent: root, shape: {type: sphere, radius: 0.5}, position: [-2.4, 0, 0], color: [0.2, 0.5, 0.8]}
  - {name: s01, parent: root, shape: {type: sphere, radius: 0.5}, position: [-2.4, 0, -1.5], color: [0.2, 0.5, 0.6]}
  - {name: s02, parent: root, shape: {type: sphere, radius: 0.5}, position: [-2.4, 0, -3], color: [0.2, 0.5, 0.4]}
  - {name: s10, parent: root, shape: {type: sphere, radius: 0.5}, position: [-1.2, 0, 0], color: [0.35, 0.5, 0.8]}
  - {name: s11, parent: root, shape: {type: sphere, radius: 0.5}, position: [-1.2, 0, -1.5], color: [0.35, 0.5, 0.6]}
  - {name: s12, parent: root, shape: {type: sphere, radius: 0.5}, position: [-1.2, 0, -3], color: [0.35, 0.5, 0.4]}
  - {name: s20, parent: root, shape: {type: sphere, radius: 0.5}, position: [0, 0, 0], color: [0.5, 0.5, 0.8]}
  - {name: s21, parent: root, shape: {type: sphere, radius: 0.5}, position: [0, 0, -1.5], color: [0.5, 0.5, 0.6]}
  - {name: s22, parent: root, shape: {type: sphere, radius: 0.5}, position: [0, 0, -3], color: [0.5, 0.5, 0.4]}
  - {name: s30, parent: root, shape: {type: sphere, radius: 0.5}, position: [1.2, 0, 0], color: [0.65, 0.5, 0.8]}
  - {name: s31, parent: root, shape: {type: sphere, radius: 0.5}, position: [1.2, 0, -1.5], color: [0.65, 0.5, 0.6]}
  - {name: s32, parent: root, shape: {type: sphere, radius: 0.5}, position: [1.2, 0, -3], color: [0.65, 0.5, 0.4]}
  - {name: s40, parent: root, shape: {type: sphere, radius: 0.5}, position: [2.4, 0, 0], color: [0.8, 0.5, 0.8]}
  - {name: s41, parent: root, shape: {type: sphere, radius: 0.5}, position: [2.4, 0, -1.5], color: [0.8, 0.5, 0.6]}
  - {name: s42, parent: root, shape: {type: sphere, radius: 0.5}, position: [2.4, 0, -3], color: [0.8, 0.5, 0.4]}
  - {name: ground, shape: {type: plane, size: 100}, position: [0, -0.5, 0], color: [0.8, 0.8, 0.8]}
