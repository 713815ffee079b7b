# Motion blur: a propeller spinning a third of a turn a frame (its blades blur along arcs), a ball
# thrown across the view, a satellite orbiting a turning pivot (a child inheriting its parent's
# motion), and a camera that pans to follow; depth of field keeps the propeller in focus. The shutter is
# half a frame (180 degrees), centred on each frame. The video: docs/video.md, "Motion blur".
keyray: 1
render:
  resolution: [640, 360]
  frames: [1, 48]
  fps: 24
  spp: 32
  max_bounces: 3
  seed: 0
  shutter: 0.5             # open for half a frame, centred (or [-0.25, 0.25], or {length: 0.5, placement: center})
  motion_steps: auto       # per object, from how far it moves and turns inside the shutter
  output: ../output/motion-blur/frame_####.png
camera:
  position: {keys: [[1, [-2, 1.6, -6]], [48, [2, 1.6, -6]]]}
  look_at: {keys: [[1, [-0.6, 0.8, 0]], [48, [0.6, 0.8, 0]]]}
  fov: 40
  aperture: 2.8
  focal_length: 50
  focus: hub
environment: {type: gradient, top: [0.35, 0.45, 0.65], bottom: [0.08, 0.08, 0.1]}
materials:
  blade: {type: diffuse, color: [0.9, 0.75, 0.4]}
  floor: {type: diffuse, color: [0.5, 0.5, 0.5]}
lights:
  - {name: key, type: point, position: [3, 6, -4], intensity: 120}
  - {name: fill, type: directional, direction: [-1, -1, 1], intensity: 0.5}
objects:
  - name: hub
    shape: {type: cylinder, radius: 0.12, height: 0.2}
    position: [0, 1.2, 0]
    orientation: [0.7071068, 0.7071068, 0, 0]   # its axis towards the camera
  - name: spin
    parent: hub
    rotation: {extrapolate: linear, keys: [[1, [0, 0, 0]], [2, [0, 120, 0]]]}   # 120 degrees a frame
  - {name: blade1, parent: spin, shape: {type: box, size: [1.4, 0.04, 0.18]}, position: [0.7, 0, 0], material: blade}
  - {name: blade2, parent: spin, shape: {type: box, size: [1.4, 0.04, 0.18]}, position: [-0.35, 0, -0.606], rotation: [0, 120, 0], material: blade}
  - {name: blade3, parent: spin, shape: {type: box, size: [1.4, 0.04, 0.18]}, position: [-0.35, 0, 0.606], rotation: [0, 240, 0], material: blade}
  - name: ball
    shape: {type: sphere, radius: 0.25}
    color: [0.9, 0.2, 0.1]
    position:
      interpolation: linear
      extrapolate: cycle
      keys: [[1, [-4, 0.25, -1.5]], [12, [4, 0.25, -1.5]], [23, [-4, 0.25, -1.5]]]   # 0.73 units a frame, there and back
  - name: pivot
    position: [0, 1.2, 1.5]
    rotation: {extrapolate: linear, keys: [[1, [0, 0, 0]], [2, [0, 15, 0]]]}
  - {name: satellite, parent: pivot, shape: {type: sphere, radius: 0.18}, position: [2.2, 0, 0], color: [0.2, 0.6, 0.9]}
  - {name: ground, shape: {type: plane, size: [30, 30]}, material: floor}
