# Khronos' DamagedHelmet (glTF, CC BY 4.0: scenes/models/DamagedHelmet/, with its LICENSE.md and README.md
# naming the authors) on a turntable: its base-colour and metal-roughness textures, 2048 x 2048 JPEGs in
# the GLB, read from memory through the texture cache. Lit by a strong key, a fill and a rim light under a
# dim gradient sky (an HDR environment map comes with the environment-map work).
# Time one frame: see docs/PERFORMANCE.md, "Textures".
keyray: 1
render: {resolution: [640, 360], frames: [1, 96], fps: 24, spp: 16, max_bounces: 4, seed: 0, loop: true,
         texture_cache_mb: 256, output: "../output/helmet/frame_####.png"}
camera: {position: [0, 0.35, 3.4], look_at: [0, 0, 0], fov: 38}
environment: {type: gradient, top: [0.6, 0.65, 0.75], bottom: [0.15, 0.13, 0.12], intensity: 0.6}
lights:
  - {name: key, type: quad, position: [-2.5, 3, 3.5], size: [2, 2], target: [0, 0, 0], intensity: 14}
  - {name: fill, type: quad, position: [3.5, 1, 2.5], size: [3, 3], target: [0, 0, 0], color: [0.85, 0.9, 1], intensity: 3}
  - {name: rim, type: quad, position: [0.5, 3, -3.5], size: [2, 2], target: [0, 0, 0], intensity: 12}
objects:
  - name: platform   # an empty: the turning pivot
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [97, [0, 360, 0]]]}
  - {name: helmet, parent: platform, gltf: "models/DamagedHelmet/DamagedHelmet.glb"}
