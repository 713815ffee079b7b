# Golden case: a textured, normal-mapped pbr object under an HDR map. Khronos' DamagedHelmet (CC BY 4.0,
# scenes/models/DamagedHelmet/: base colour, metal-roughness, normal and emissive textures embedded in the
# GLB) in a three-quarter view like its screenshot, lit by the studio map (CC0, scenes/hdri/) only.
keyray: 1
render: {resolution: [128, 128], frames: 1, spp: 4, max_bounces: 2, seed: 7, texture_cache_mb: 64}
camera: {position: [0, 0.3, 3.3], look_at: [0, 0, 0], fov: 36}
environment: {type: map, file: ../../../../scenes/hdri/studio.exr, intensity: 1.5}
objects:
  - {name: helmet, rotation: [0, -45, 0], gltf: ../../../../scenes/models/DamagedHelmet/DamagedHelmet.glb}
