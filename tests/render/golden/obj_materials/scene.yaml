# Golden case: an OBJ with per-face .mtl materials, one of them textured (map_Kd). The floor's vt put
# checker.png's top-left corner at (-1, 0, -1), nearest the camera and on the image's right (the camera
# looks along +Z): its red "UP" label reads upside down there ("dn"), turned, not mirrored.
keyray: 1
render: {resolution: [128, 96], frames: 1, spp: 8, max_bounces: 2, seed: 5}
camera: {position: [0, 2.2, -3], look_at: [0, 0.3, 0], fov: 45}
environment: {color: [0.25, 0.27, 0.3]}
lights:
  - {name: key, type: point, position: [-1.5, 3, -2], intensity: 12}
objects:
  - {name: model, shape: {type: mesh, file: two.obj}}
