#pragma once
/// \file
/// Image textures in a scene description: which image, how its coordinates are mapped, how its values
/// are read, and which material parameter it drives. Plain data: the scene layer never reads images
/// (the render layer looks them up through io::TextureSystem); it only checks that files exist.

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace keyray::scene {

/// What a lookup outside [0, 1] sees: glTF's REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT; and black.
enum class TextureWrap { Repeat, Clamp, Mirror, Black };

/// How the stored values become linear numbers: `srgb` decodes the sRGB transfer curve (colour images),
/// `linear` takes them as they are (data: normal maps, metal-roughness, masks; EXR and HDR images).
enum class TextureColorSpace { Srgb, Linear };

/// The texture coordinate transform of KHR_texture_transform (and the scene file's uv_scale, uv_offset,
/// uv_rotation): uv' = offset + R(rotation) * (scale * uv), rotation in radians counter-clockwise in
/// glTF's own sense (the spec's matrix).
struct UvTransform {
    glm::dvec2 scale{1, 1};
    glm::dvec2 offset{0, 0};
    double rotation = 0;
    bool identity() const { return scale == glm::dvec2(1) && offset == glm::dvec2(0) && rotation == 0; }
    /// The 3 x 3 matrix of the spec: translation * rotation * scale (column-major, acts on (u, v, 1)).
    glm::dmat3 matrix() const {
        const double c = std::cos(rotation), s = std::sin(rotation);
        // KHR_texture_transform: rotation = [[cos, sin, 0], [-sin, cos, 0], [0, 0, 1]] written row by row
        return glm::dmat3(glm::dvec3(c * scale.x, -s * scale.x, 0), glm::dvec3(s * scale.y, c * scale.y, 0), glm::dvec3(offset, 1));
    }
    glm::dvec2 apply(glm::dvec2 uv) const {
        const glm::dvec3 r = matrix() * glm::dvec3(uv, 1);
        return {r.x, r.y};
    }
};

/// One image and how it is read.
struct TextureRef {
    std::string path;    ///< a resolved file path; for an embedded image, a unique name ("model.glb#image2.png")
    std::shared_ptr<const std::vector<unsigned char>> bytes;  ///< an embedded image's encoded file, or null
    std::string where;   ///< the scene or model location, for messages ("scene.yaml:12:7: materials.wood.color")
    TextureColorSpace colorSpace = TextureColorSpace::Srgb;
    TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
    UvTransform transform;
    int texCoord = 0;    ///< which UV set: 0 or 1 (glTF TEXCOORD_0, TEXCOORD_1)
    /// Which channel drives a number (0 r, 1 g, 2 b, 3 a; glTF's metallic is 2, roughness 1); colours use rgb.
    int channel = 0;
    bool operator==(const TextureRef& o) const {
        return path == o.path && colorSpace == o.colorSpace && wrapS == o.wrapS && wrapT == o.wrapT && texCoord == o.texCoord &&
               channel == o.channel && transform.scale == o.transform.scale && transform.offset == o.transform.offset &&
               transform.rotation == o.transform.rotation;
    }
};

/// A material parameter driven by a texture: per hit, the parameter's value (its factor) times the
/// texture's value there.
struct TexturedParam {
    std::string param;  ///< the kind's parameter name ("color", "roughness", ...)
    TextureRef texture;
};

/// A tangent-space normal map (glTF's normalTexture): rgb in [0, 1] is the normal 2 rgb - 1 in the
/// frame (tangent, bitangent, normal); x and y are multiplied by `scale`.
struct NormalMap {
    TextureRef texture;
    double scale = 1;
};

/// How a material's alpha is used (glTF's alphaMode): ignored, a cut-out at `cutoff`, or a coverage
/// that stochastic transparency lets rays through in proportion to.
enum class AlphaMode { Opaque, Mask, Blend };

/// A material's alpha: `factor` times the texture's channel (glTF: baseColorFactor's A times the base
/// colour texture's A; .mtl: `d` times `map_d`).
struct Alpha {
    AlphaMode mode = AlphaMode::Opaque;
    double cutoff = 0.5;  ///< Mask: surfaces with alpha below it are not there
    double factor = 1;
    std::optional<TextureRef> texture;  ///< its `channel` is the alpha
};

/// The textures of one material.
struct MaterialTextures {
    std::vector<TexturedParam> params;
    std::optional<NormalMap> normalMap;
    Alpha alpha;
    bool empty() const { return params.empty() && !normalMap && alpha.mode == AlphaMode::Opaque; }
};

/// The one rule for where a model's texture files are: relative to the model's folder, as the model's
/// own text gives them (a URI's percent-escapes decoded), and inside that folder's tree like every file
/// a model refers to (resolveModelReference: 65 when it leaves it, 66 when it is missing, naming \p what
/// and the reference). Returns the resolved path.
std::string resolveModelTexture(const std::string& modelPath, const std::string& uri, const std::string& what);

}  // namespace keyray::scene
