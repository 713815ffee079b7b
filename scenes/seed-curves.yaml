# One object per interpolation kind moving side by side: the same keys (uneven in time and in value),
# so the difference between the interpolants can be seen in one video. Left to right: linear, ease, natural, hermite, finite-difference, catmull-rom, bspline, bezier, monotone, step.
# The keys are marked by small white posts at the key heights, behind each ball's lane.
keyray: 1
render: {resolution: [960, 400], frames: [1, 96], fps: 24, spp: 12, max_bounces: 2, seed: 3, output: ../output/seed-curves/frame_####.png}
camera: {position: [0, 2.2, -13], look_at: [0, 1.6, 0], fov: 30}
environment: {type: gradient, top: [0.3, 0.35, 0.45], bottom: [0.05, 0.05, 0.05]}
lights: [{name: key, type: quad, position: [-3, 8, -6], size: [6, 6], target: [0, 1, 0], intensity: 3}]
objects:
  - {name: floor, shape: {type: plane, size: 60}, material: {color: [0.35, 0.35, 0.38]}}
  - {name: wall, shape: {type: box, size: [14, 6, 0.2]}, position: [0, 3, 1.2], material: {color: [0.5, 0.5, 0.52]}}
  - name: linear
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#e6194b"}
    position: {interpolation: linear, keys: [{frame: 1, value: [5.4, 0.4, 0]}, {frame: 20, value: [5.4, 3.2, 0]}, {frame: 32, value: [5.4, 1.0, 0]}, {frame: 60, value: [5.4, 2.6, 0]}, {frame: 72, value: [5.4, 2.4, 0]}, {frame: 96, value: [5.4, 0.4, 0]}]}
  - {name: key-linear-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [5.4, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-linear-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [5.4, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-linear-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [5.4, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-linear-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [5.4, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: ease
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#f58231"}
    position: {interpolation: ease, keys: [{frame: 1, value: [4.2, 0.4, 0]}, {frame: 20, value: [4.2, 3.2, 0]}, {frame: 32, value: [4.2, 1.0, 0]}, {frame: 60, value: [4.2, 2.6, 0]}, {frame: 72, value: [4.2, 2.4, 0]}, {frame: 96, value: [4.2, 0.4, 0]}]}
  - {name: key-ease-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [4.2, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-ease-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [4.2, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-ease-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [4.2, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-ease-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [4.2, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: natural
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#ffe119"}
    position: {interpolation: natural, keys: [{frame: 1, value: [3.0, 0.4, 0]}, {frame: 20, value: [3.0, 3.2, 0]}, {frame: 32, value: [3.0, 1.0, 0]}, {frame: 60, value: [3.0, 2.6, 0]}, {frame: 72, value: [3.0, 2.4, 0]}, {frame: 96, value: [3.0, 0.4, 0]}]}
  - {name: key-natural-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [3.0, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-natural-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [3.0, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-natural-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [3.0, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-natural-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [3.0, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: hermite
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#bfef45"}
    position: {interpolation: hermite, keys: [{frame: 1, value: [1.8, 0.4, 0], tangent: [0, -0.05, 0]}, {frame: 20, value: [1.8, 3.2, 0], tangent: [0, -0.05, 0]}, {frame: 32, value: [1.8, 1.0, 0], tangent: [0, -0.05, 0]}, {frame: 60, value: [1.8, 2.6, 0], tangent: [0, -0.05, 0]}, {frame: 72, value: [1.8, 2.4, 0], tangent: [0, -0.05, 0]}, {frame: 96, value: [1.8, 0.4, 0], tangent: [0, -0.05, 0]}]}
  - {name: key-hermite-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [1.8, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-hermite-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [1.8, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-hermite-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [1.8, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-hermite-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [1.8, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: finite-difference
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#3cb44b"}
    position: {interpolation: finite-difference, keys: [{frame: 1, value: [0.6, 0.4, 0]}, {frame: 20, value: [0.6, 3.2, 0]}, {frame: 32, value: [0.6, 1.0, 0]}, {frame: 60, value: [0.6, 2.6, 0]}, {frame: 72, value: [0.6, 2.4, 0]}, {frame: 96, value: [0.6, 0.4, 0]}]}
  - {name: key-finite-difference-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [0.6, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-finite-difference-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [0.6, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-finite-difference-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [0.6, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-finite-difference-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [0.6, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: catmull-rom
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#42d4f4"}
    position: {interpolation: catmull-rom, keys: [{frame: 1, value: [-0.6, 0.4, 0]}, {frame: 20, value: [-0.6, 3.2, 0]}, {frame: 32, value: [-0.6, 1.0, 0]}, {frame: 60, value: [-0.6, 2.6, 0]}, {frame: 72, value: [-0.6, 2.4, 0]}, {frame: 96, value: [-0.6, 0.4, 0]}]}
  - {name: key-catmull-rom-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-0.6, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-catmull-rom-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-0.6, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-catmull-rom-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-0.6, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-catmull-rom-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-0.6, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: bspline
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#4363d8"}
    position: {interpolation: bspline, keys: [{frame: 1, value: [-1.8, 0.4, 0]}, {frame: 20, value: [-1.8, 3.2, 0]}, {frame: 32, value: [-1.8, 1.0, 0]}, {frame: 60, value: [-1.8, 2.6, 0]}, {frame: 72, value: [-1.8, 2.4, 0]}, {frame: 96, value: [-1.8, 0.4, 0]}]}
  - {name: key-bspline-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-1.8, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bspline-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-1.8, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bspline-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-1.8, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bspline-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-1.8, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: bezier
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#911eb4"}
    position: {interpolation: bezier, keys: [{frame: 1, value: [-3.0, 0.4, 0], handle_out: [-3.0, 3.6, 0]}, {frame: 20, value: [-3.0, 3.2, 0]}, {frame: 32, value: [-3.0, 1.0, 0]}, {frame: 60, value: [-3.0, 2.6, 0]}, {frame: 72, value: [-3.0, 2.4, 0]}, {frame: 96, value: [-3.0, 0.4, 0]}]}
  - {name: key-bezier-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-3.0, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bezier-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-3.0, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bezier-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-3.0, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-bezier-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-3.0, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: monotone
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#f032e6"}
    position: {interpolation: monotone, keys: [{frame: 1, value: [-4.2, 0.4, 0]}, {frame: 20, value: [-4.2, 3.2, 0]}, {frame: 32, value: [-4.2, 1.0, 0]}, {frame: 60, value: [-4.2, 2.6, 0]}, {frame: 72, value: [-4.2, 2.4, 0]}, {frame: 96, value: [-4.2, 0.4, 0]}]}
  - {name: key-monotone-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-4.2, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-monotone-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-4.2, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-monotone-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-4.2, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-monotone-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-4.2, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - name: step
    shape: {type: sphere, radius: 0.3}
    material: {type: diffuse, color: "#a9a9a9"}
    position: {interpolation: step, keys: [{frame: 1, value: [-5.4, 0.4, 0]}, {frame: 20, value: [-5.4, 3.2, 0]}, {frame: 32, value: [-5.4, 1.0, 0]}, {frame: 60, value: [-5.4, 2.6, 0]}, {frame: 72, value: [-5.4, 2.4, 0]}, {frame: 96, value: [-5.4, 0.4, 0]}]}
  - {name: key-step-0, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-5.4, 3.2, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-step-1, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-5.4, 1.0, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-step-2, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-5.4, 2.6, 1.05], material: {color: [0.95, 0.95, 0.95]}}
  - {name: key-step-3, shape: {type: box, size: [0.5, 0.04, 0.04]}, position: [-5.4, 2.4, 1.05], material: {color: [0.95, 0.95, 0.95]}}
