// Scene loading and validation: the YAML text of a scene file, parsed, checked and evaluated at its
// first and last frames, as `keyray validate` does. Models the scene names resolve in the scratch
// folder, where nothing is (a missing-file answer).
#include "fuzz_common.hpp"

#include <keyray/scene/camera_clearance.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/degenerate.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <cctype>

namespace {

/// Whether an `array: {count: ...}` may ask for more than 1,000 elements. Such scenes are legitimately
/// slow (100,000 objects take a minute under the sanitizers), which libFuzzer would report as a hang;
/// tests/bad/scene/arrays-60k.yaml covers them, in time, in the test suites instead.
bool largeArray(const std::string& text) {
    for (std::size_t at = text.find("count"); at != std::string::npos; at = text.find("count", at + 1)) {
        double product = 1;
        std::size_t numbers = 0;
        for (std::size_t i = at + 5; i < text.size() && i < at + 60 && numbers < 3;) {
            if (!std::isdigit(static_cast<unsigned char>(text[i]))) {
                ++i;
                continue;
            }
            double value = 0;
            for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) value = value * 10 + (text[i] - '0');
            product *= value;
            ++numbers;
        }
        if (product > 1000) return true;
    }
    return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    if (largeArray(text)) return -1;  // not added to the corpus
    keyray::fuzz::expectAnswer([&] {
        const keyray::scene::SceneDesc scene = keyray::scene::parseScene(text, "fuzz.yaml", keyray::fuzz::scratchFolder());
        (void)keyray::scene::listChannels(scene);
        (void)keyray::scene::checkCameraClearance(scene);
        (void)keyray::scene::degenerateSceneWarnings(scene);
        (void)keyray::scene::evaluate(scene, scene.render.firstFrame);
        (void)keyray::scene::evaluate(scene, scene.render.lastFrame);
    });
    return 0;
}
