# Golden case: the path rig (constant speed, ease, look-ahead, banking) flying past a turning platform;
# the orbit rig has its own case.
keyray: 1
render: {resolution: [96, 54], frames: [1, 4], fps: 8, spp: 8, max_bounces: 2, seed: 7, loop: true}
camera:
  path:
    points: {interpolation: catmull-rom, keys: [[1, [-4, 1.5, -4]], [3, [0, 1, -5]], [5, [4, 2, -3]]]}
    ease: 0.25
    look_ahead: 3
    bank: 20
  fov: 50
environment: {color: [0.2, 0.22, 0.3]}
lights: [{name: key, type: point, position: [2, 5, -4], intensity: 40}]
objects:
  - name: platform
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [5, [0, 360, 0]]]}
  - {name: block, parent: platform, shape: {type: box, size: [1.6, 0.8, 0.6]}, position: [0, 0.4, 0], color: [0.8, 0.4, 0.2]}
  - {name: marker, parent: platform, shape: {type: sphere, radius: 0.2}, position: [0.8, 1, 0], color: [0.2, 0.6, 0.9]}
  - {name: floor, shape: {type: plane, size: 40}}
