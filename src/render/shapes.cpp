#include <keyray/render/shapes.hpp>

#include <keyray/core/error.hpp>

namespace keyray::render {

Prototype makePrototype(const scene::ShapeDesc& shape) {
    if (shape.isEmpty()) throw Error(ErrorKind::Internal, "an empty has no shape");
    return std::visit([](const auto& kind) { return kind.build(); }, shape.kind);
}

}  // namespace keyray::render
