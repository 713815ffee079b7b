# Golden case: UV orientation. Khronos' TextureCoordinateTest (CC0, LICENSE.md and README.md beside it):
# each coloured square must show its label upright in its own corner ("Top Left" top left, ...), with the
# checker marks in the corners the README gives, as in the model's screenshot.
keyray: 1
render: {resolution: [128, 128], frames: 1, spp: 4, max_bounces: 1, seed: 3}
camera: {position: [0, 0, 3.8], look_at: [0, 0, 0], fov: 40}
environment: {color: [0.4, 0.4, 0.55]}
lights:
  - {name: key, type: directional, direction: [0, 0, -1], intensity: 2.5}
objects:
  - {name: model, gltf: TextureCoordinateTest.glb}
