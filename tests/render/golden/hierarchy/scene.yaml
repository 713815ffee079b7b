# Golden case: parenting (an empty pivot, a three-level chain), a camera following an object,
# quaternion orientation with slerp, visibility switching, cycle extrapolation.
keyray: 1
render: {resolution: [96, 54], frames: [1, 4], fps: 12, spp: 8, max_bounces: 2, seed: 5}
camera: {position: [0, 2.5, -5], look_at: moon, fov: 40}
environment: {color: [0.15, 0.15, 0.2]}
lights: [{name: key, type: point, position: [2, 5, -3], intensity: 40}]
objects:
  - name: pivot
    rotation: {interpolation: linear, extrapolate: cycle, keys: [[1, [0, 0, 0]], [3, [0, 90, 0]]]}
  - {name: planet, parent: pivot, shape: {type: sphere, radius: 0.5}, position: [1.5, 0.5, 0], color: [0.2, 0.5, 0.9],
     orientation: {keys: [[1, [1, 0, 0, 0]], [4, [0.7071, 0.7071, 0, 0]]]}}
  - {name: moon, parent: planet, shape: {type: box, size: 0.25}, position: [0, 0, 0.9], color: [0.9, 0.9, 0.8]}
  - {name: blinker, shape: {type: cylinder, radius: 0.2, height: 0.6}, position: [-1.2, 0.3, 0.5], visible: {keys: [[1, true], [3, false]]}}
  - {name: floor, shape: {type: plane, size: 20}}
