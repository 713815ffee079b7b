#pragma once
// What made a frame: recorded in every frame keyray writes (the `keyray:provenance` string
// attribute: a PNG text chunk, an EXR header attribute), and compared before a frame is skipped, so
// that only the frame that would be rendered now counts as done.

#include <keyray/scene/scene_desc.hpp>

#include <string>
#include <utility>
#include <vector>

namespace keyray::cli {

/// The attribute name in the image files.
inline constexpr const char* kProvenanceAttribute = "keyray:provenance";

/// Ordered fields: keyray (version), frame, resolution, spp, seed, max_bounces, format, aovs, noise,
/// embree_isa, scene (a hash of the scene file's bytes and the size and modification time of every
/// model file it uses). Written as "name=value; name=value".
using Provenance = std::vector<std::pair<std::string, std::string>>;

/// The frame-independent fields' inputs, as the render will use them.
struct ProvenanceInputs {
    int width = 0, height = 0, spp = 0, maxBounces = 0;
    std::uint64_t seed = 0;
    std::string format;  ///< "png" or "exr"
    bool aovs = false, fixedNoise = false;
    bool noTextures = false;
    std::string embreeIsa;  ///< empty: Embree's choice
    std::string display = "standard";  ///< PNG: the view transform, look and exposure ("standard": the default)
    bool denoise = false;
    std::string shutter;    ///< the command line's --shutter as open,close frames; empty: the scene's
    std::string sampling;   ///< the command line's sampling overrides (--sampler, --noise-threshold, ...), "" for none
};

/// The hash of what in \p scene's files affects pixels: its source file's bytes, plus the path, size
/// and modification time of each model file (shapes with a `file`, glTF imports). "unsaved" for a
/// scene whose source file cannot be read, such as one parsed from text (a frame made from it is
/// never up to date).
std::string sceneContentHash(const scene::SceneDesc& scene);

/// The provenance of \p frame rendered now.
Provenance makeProvenance(const ProvenanceInputs& inputs, const std::string& sceneHash, int frame);

std::string formatProvenance(const Provenance& provenance);
Provenance parseProvenance(const std::string& text);

/// Why a file with \p recorded provenance is not the frame \p wanted describes, field by field in
/// words ("rendered at 160x90, 2 spp"); empty when it is.
std::string provenanceDifference(const Provenance& wanted, const Provenance& recorded);

}  // namespace keyray::cli
