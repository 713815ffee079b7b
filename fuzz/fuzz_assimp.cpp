// The Assimp loader (FBX, Collada, PLY, STL, 3DS, ... behind keyray's checks): the whole file as one
// mesh with smoothing on, then its node hierarchy and first clip as objects. The input's first bytes
// choose its extension, as a user's file name would (so that keyray's own ASCII PLY and STL checks and
// Assimp's importer for that extension run): "ply" .ply, "solid" .stl, "Kaydara" or "; FBX" .fbx,
// "<?xml" .dae, anything else .3ds (a binary chunk format, read by signature).
//
// Assimp parses each input first in keyray's child process (parseInChild): a crash, hang or sanitizer
// report there is Assimp's, answered as the file's "cannot be read" error, not a finding. What is
// fuzzed is keyray's own code around it: the PLY and STL pre-checks, the fork and wait, and the
// conversion of the parent's aiScene. The child's CPU limit is 1 s here (keyray's is 60 s) so that a
// hang inside Assimp is that answer, well inside libFuzzer's 10 s timeout: an input that parses just
// under the limit is parsed four times (a child and the parent, for the mesh and for the hierarchy).
// A 5 s limit let a 666-byte PLY that Assimp parses in 4.7 s of CPU time take 19 s in all.
#include "fuzz_common.hpp"

#include <keyray/scene/assimp_import.hpp>

#include <string_view>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    keyray::scene::ImporterLimits limits;
    limits.cpuSeconds = 1;
    keyray::scene::setImporterLimits(limits);
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto starts = [&](std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; };
    const char* name = starts("ply")                            ? "model.ply"
                       : starts("solid") || size % 50 == 34     ? "model.stl"  // binary STL: 84 + 50 n bytes
                       : starts("Kaydara") || starts("; FBX")   ? "model.fbx"
                       : starts("<?xml") || starts("<COLLADA")  ? "model.dae"
                                                                : "model.3ds";
    const std::string path = keyray::fuzz::writeInput(data, size, name);
    keyray::fuzz::expectAnswer([&] { (void)keyray::scene::loadAssimpMesh(path, {true, 60}); });
    keyray::fuzz::expectAnswer([&] { (void)keyray::scene::importAssimp(path, "model", -1, 0); });
    return 0;
}
