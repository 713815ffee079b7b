#include <keyray/scene/textures.hpp>

#include <keyray/core/paths.hpp>

namespace keyray::scene {

std::string resolveModelTexture(const std::string& modelPath, const std::string& uri, const std::string& what) {
    // A URI's percent-escapes ("my%20wood.png") name the file's own characters
    std::string name;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        auto hex = [](char c) { return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1; };
        if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
            name += char(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
            i += 2;
        } else {
            name += uri[i];
        }
    }
    // Inside the model's folder tree, as every file a model refers to (docs/SECURITY.md)
    return resolveModelReference(modelPath, name, what);
}

}  // namespace keyray::scene
