# Khronos' DamagedHelmet (glTF, CC BY 4.0: scenes/models/DamagedHelmet/, with its LICENSE.md and README.md
# naming the authors) on a turntable under the courtyard HDR map (CC0, scenes/hdri/): its pbr material
# with base-colour, metal-roughness, normal and emissive textures (2048 x 2048 JPEGs in the GLB, read from
# memory through the texture cache) and a soft key light.
# Time one frame textured and untextured (--no-textures): docs/PERFORMANCE.md, "Textures".
keyray: 1
render: {resolution: [640, 360], frames: [1, 96], fps: 24, spp: 16, max_bounces: 4, seed: 0, loop: true,
         texture_cache_mb: 256, output: "../output/helmet/frame_####.png"}
camera: {position: [0, 0.35, 3.4], look_at: [0, 0, 0], fov: 38}
environment: {type: map, file: hdri/courtyard.exr, intensity: 1}
lights:
  - {name: key, type: quad, position: [-2.5, 3, 3.5], size: [2, 2], target: [0, 0, 0], intensity: 4}
objects:
  - name: platform   # an empty: the turning pivot
    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [97, [0, 360, 0]]]}
  - {name: helmet, parent: platform, gltf: "models/DamagedHelmet/DamagedHelmet.glb"}
