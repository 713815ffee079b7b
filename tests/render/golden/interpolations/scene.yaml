# Golden case: every interpolation kind in motion, one sphere each, the same keys.
keyray: 1
render: {resolution: [120, 40], frames: [3, 6], fps: 8, spp: 8, max_bounces: 1, seed: 4}
camera: {position: [0, 1, -9], look_at: [0, 1, 0], fov: 20}
environment: {color: [0.3, 0.3, 0.3]}
lights: [{name: key, type: directional, direction: [0.3, -1, 0.5], intensity: 2}]
objects:
  - name: step
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: step, keys: [{frame: 1, value: [-2.7, 0.3, 0]}, {frame: 4, value: [-2.7, 1.8, 0]}, {frame: 6, value: [-2.7, 0.8, 0]}, {frame: 9, value: [-2.7, 1.5, 0]}]}
  - name: linear
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: linear, keys: [{frame: 1, value: [-2.1, 0.3, 0]}, {frame: 4, value: [-2.1, 1.8, 0]}, {frame: 6, value: [-2.1, 0.8, 0]}, {frame: 9, value: [-2.1, 1.5, 0]}]}
  - name: ease
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: ease, keys: [{frame: 1, value: [-1.5, 0.3, 0]}, {frame: 4, value: [-1.5, 1.8, 0]}, {frame: 6, value: [-1.5, 0.8, 0]}, {frame: 9, value: [-1.5, 1.5, 0]}]}
  - name: natural
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: natural, keys: [{frame: 1, value: [-0.9, 0.3, 0]}, {frame: 4, value: [-0.9, 1.8, 0]}, {frame: 6, value: [-0.9, 0.8, 0]}, {frame: 9, value: [-0.9, 1.5, 0]}]}
  - name: hermite
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: hermite, keys: [{frame: 1, value: [-0.3, 0.3, 0], tangent: [0, 0.3, 0]}, {frame: 4, value: [-0.3, 1.8, 0], tangent: [0, 0.3, 0]}, {frame: 6, value: [-0.3, 0.8, 0], tangent: [0, 0.3, 0]}, {frame: 9, value: [-0.3, 1.5, 0], tangent: [0, 0.3, 0]}]}
  - name: finite-difference
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: finite-difference, keys: [{frame: 1, value: [0.3, 0.3, 0]}, {frame: 4, value: [0.3, 1.8, 0]}, {frame: 6, value: [0.3, 0.8, 0]}, {frame: 9, value: [0.3, 1.5, 0]}]}
  - name: catmull-rom
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: catmull-rom, keys: [{frame: 1, value: [0.9, 0.3, 0]}, {frame: 4, value: [0.9, 1.8, 0]}, {frame: 6, value: [0.9, 0.8, 0]}, {frame: 9, value: [0.9, 1.5, 0]}]}
  - name: bspline
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: bspline, keys: [{frame: 1, value: [1.5, 0.3, 0]}, {frame: 4, value: [1.5, 1.8, 0]}, {frame: 6, value: [1.5, 0.8, 0]}, {frame: 9, value: [1.5, 1.5, 0]}]}
  - name: bezier
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: bezier, keys: [{frame: 1, value: [2.1, 0.3, 0], handle_out: [0, 2.4, 0]}, {frame: 4, value: [2.1, 1.8, 0]}, {frame: 6, value: [2.1, 0.8, 0]}, {frame: 9, value: [2.1, 1.5, 0]}]}
  - name: monotone
    shape: {type: sphere, radius: 0.22}
    position: {interpolation: monotone, keys: [{frame: 1, value: [2.7, 0.3, 0]}, {frame: 4, value: [2.7, 1.8, 0]}, {frame: 6, value: [2.7, 0.8, 0]}, {frame: 9, value: [2.7, 1.5, 0]}]}
