# Sourced by the Blender comparisons (blender_units.sh, blender_envmap.sh): exits 77 (CTest: skipped)
# without blender on PATH, 1 without oiiotool.
if ! command -v blender >/dev/null 2>&1; then
  echo "SKIP: blender is not on PATH (Debian: apt-get install blender); the Cycles comparison needs it"
  exit 77
fi
command -v oiiotool >/dev/null || { echo "FAIL: oiiotool (OpenImageIO tools) is not on PATH"; exit 1; }
