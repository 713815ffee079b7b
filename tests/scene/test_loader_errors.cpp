// Bad scenes: one test per kind of bad input, asserting the exact message (file, line, column, key
// path, what was expected, what was found) and the error kind (the exit code's source).

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace keyray::scene {
namespace {

struct BadScene {
    const char* label;
    const char* yaml;
    const char* message;
};

std::ostream& operator<<(std::ostream& out, const BadScene& c) { return out << c.label; }

class LoaderErrors : public testing::TestWithParam<BadScene> {};

TEST_P(LoaderErrors, ExactMessage) {
    const BadScene& c = GetParam();
    try {
        parseScene(c.yaml, "scene.yaml", "/scenes");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), c.message);
        EXPECT_EQ(e.kind(), ErrorKind::Data);
    }
}

const BadScene kBadScenes[] = {
    {"WrongVectorLength", "keyray: 1\nobjects:\n  - name: ball\n    shape: {type: sphere}\n    rotation: [0, 90]\n",
     "scene.yaml:5:15: objects[0].rotation: expected a list of 3 numbers, got 2"},
    {"KeyValueWrongLength",
     "keyray: 1\nobjects:\n  - name: ball\n    shape: {type: sphere}\n    position: {keys: [[1, [0, 0, 0]], [2, [1, 2]]]}\n",
     "scene.yaml:5:43: objects[0].position.keys[1][1]: expected a list of 3 numbers, got 2"},
    {"UnknownKeySuggestion", "keyray: 1\nmaterials:\n  red: {colour: [1, 0, 0]}\n",
     "scene.yaml:3:9: materials.red: unknown key 'colour' (did you mean 'color'?)"},
    {"UnknownKeyNoSuggestion", "keyray: 1\nrender: {frobnicate: 2}\n", "scene.yaml:2:10: render: unknown key 'frobnicate'"},
    {"UnknownTopLevelKey", "keyray: 1\nobject: []\n", "scene.yaml:2:1: unknown key 'object' (did you mean 'objects'?)"},
    {"DuplicateKey", "keyray: 1\nrender:\n  fps: 24\n  spp: 4\n  fps: 30\n",
     "scene.yaml:5:3: render: duplicate key 'fps' (first at line 3)"},
    {"NaN", "keyray: 1\ncamera: {fov: .nan}\n", "scene.yaml:2:15: camera.fov: expected a finite number, got .nan"},
    {"Infinity", "keyray: 1\ncamera: {position: [0, -.inf, 1]}\n",
     "scene.yaml:2:24: camera.position[1]: expected a finite number, got -.inf"},
    {"Overflow", "keyray: 1\nrender: {fps: 1e999}\n", "scene.yaml:2:15: render.fps: expected a finite number, got 1e999"},
    {"NotANumber", "keyray: 1\nrender: {spp: lots}\n", "scene.yaml:2:15: render.spp: expected a number, got lots"},
    {"QuotedNumber", "keyray: 1\nrender: {spp: \"16\"}\n", "scene.yaml:2:15: render.spp: expected a number, got \"16\""},
    {"NotWhole", "keyray: 1\nrender: {spp: 2.5}\n", "scene.yaml:2:15: render.spp: expected a whole number, got 2.5"},
    {"KeysOutOfOrder", "keyray: 1\ncamera:\n  fov: {keys: [[1, 40], [10, 50], [5, 60]]}\n",
     "scene.yaml:3:35: camera.fov.keys[2]: frame 5 is before the previous key's frame 10"},
    {"ThreeKeysAtOneTime", "keyray: 1\ncamera:\n  fov: {keys: [[1, 40], [1, 50], [1, 60]]}\n",
     "scene.yaml:3:34: camera.fov.keys[2]: three keys at frame 1 (two make a jump, three are ambiguous)"},
    {"UnknownInterpolation", "keyray: 1\ncamera:\n  fov: {interpolation: catmullrom, keys: [[1, 40]]}\n",
     "scene.yaml:3:24: camera.fov.interpolation: unknown interpolation 'catmullrom' (did you mean 'catmull-rom'?); "
     "expected one of step, linear, ease, natural, hermite, finite-difference, catmull-rom, bspline, bezier, monotone"},
    {"UnknownMaterial", "keyray: 1\nmaterials:\n  red: {}\nobjects:\n  - {name: a, shape: {type: sphere}, material: redd}\n",
     "scene.yaml:5:48: objects[0].material: unknown material 'redd' (did you mean 'red'?)"},
    {"UnknownParent", "keyray: 1\nobjects:\n  - {name: arm, shape: {type: box}}\n  - {name: hand, shape: {type: box}, parent: amr}\n",
     "scene.yaml:4:46: objects[1].parent: unknown object 'amr' (did you mean 'arm'?)"},
    {"UnknownLookAtObject", "keyray: 1\ncamera: {look_at: ghost}\n", "scene.yaml:2:19: camera.look_at: unknown object 'ghost'"},
    {"ParentCycle",
     "keyray: 1\nobjects:\n  - {name: a, shape: {type: box}, parent: b}\n  - {name: b, shape: {type: box}, parent: a}\n",
     "scene.yaml:3:43: objects[0].parent: the parent hierarchy has a cycle: a -> b -> a"},
    {"SelfParent", "keyray: 1\nobjects:\n  - {name: a, shape: {type: box}, parent: a}\n",
     "scene.yaml:3:43: objects[0].parent: the parent hierarchy has a cycle: a -> a"},
    {"DuplicateObjectName", "keyray: 1\nobjects:\n  - {name: a, shape: {type: box}}\n  - {name: a, shape: {type: box}}\n",
     "scene.yaml:4:5: objects: duplicate object name 'a'"},
    {"MissingShapeType", "keyray: 1\nobjects:\n  - {name: a, shape: {radius: 1}}\n", "scene.yaml:3:22: objects[0].shape: missing required key 'type'"},
    {"UnknownShape", "keyray: 1\nobjects:\n  - {name: a, shape: {type: sphear}}\n",
     "scene.yaml:3:29: objects[0].shape.type: unknown shape type 'sphear' (did you mean 'sphere'?); expected one of "
     "sphere, box, plane, quad, disk, cylinder, mesh, bezier_patches"},
    {"KeyForShapeOfAnotherType", "keyray: 1\nobjects:\n  - {name: a, shape: {type: box, radius: 1}}\n",
     "scene.yaml:3:34: objects[0].shape: unknown key 'radius'"},
    {"MissingVersion", "render: {spp: 4}\n",
     "scene.yaml:1:1: missing required key 'keyray' (the format version: write 'keyray: 1' first)"},
    {"UnsupportedVersion", "keyray: 2\n", "scene.yaml:1:9: keyray: unsupported format version 2 (this keyray reads version 1)"},
    {"NotAMapping", "- just\n- a list\n", "scene.yaml:1:1: expected a scene (a mapping with keyray: 1 and its sections), got a list of 2"},
    {"YamlSyntax", "keyray: 1\nrender: {spp: 4\n", "scene.yaml:3:1: end of map flow not found"},
    {"BadHex", "keyray: 1\nmaterials:\n  a: {color: \"#ff88\"}\n",
     "scene.yaml:3:14: materials.a.color: expected a colour \"#rrggbb\", got \"#ff88\""},
    {"NegativeColour", "keyray: 1\nmaterials:\n  a: {color: [1, -0.5, 0]}\n",
     "scene.yaml:3:18: materials.a.color[1]: expected a colour component >= 0, got -0.5"},
    {"RoughnessRange", "keyray: 1\nmaterials:\n  a: {type: metal, roughness: 2}\n",
     "scene.yaml:3:31: materials.a.roughness: expected a roughness in [0, 1], got 2"},
    {"FrameAndTime", "keyray: 1\ncamera:\n  fov: {keys: [{frame: 1, time: 0, value: 40}]}\n",
     "scene.yaml:3:33: camera.fov.keys[0]: give either 'frame' or 'time', not both"},
    {"KeyWithoutFrame", "keyray: 1\ncamera:\n  fov: {keys: [{value: 40}]}\n",
     "scene.yaml:3:16: camera.fov.keys[0]: missing required key 'frame' (or 'time' in seconds)"},
    {"RotationAndOrientation",
     "keyray: 1\nobjects:\n  - {name: a, shape: {type: box}, rotation: [0, 0, 0], orientation: [1, 0, 0, 0]}\n",
     "scene.yaml:3:69: objects[0]: give either 'rotation' (Euler degrees) or 'orientation' (quaternion), not both"},
    {"VisibilityInterpolation",
     "keyray: 1\nobjects:\n  - {name: a, shape: {type: box}, visible: {interpolation: linear, keys: [[1, true], [5, false]]}}\n",
     "scene.yaml:3:44: objects[0].visible: visibility switches at keys: only step interpolation is allowed"},
    {"FramesWrittenAsARange", "keyray: 1\nrender: {frames: 1-48}\n",
     "scene.yaml:2:18: render.frames: expected [first, last], e.g. [1, 48], or one frame, got 1-48"},
    {"FramesThreeNumbers", "keyray: 1\nrender: {frames: [1, 2, 3]}\n",
     "scene.yaml:2:18: render.frames: expected [first, last], e.g. [1, 48], or one frame, got a list of 3"},
    {"FramesMapping", "keyray: 1\nrender: {frames: {first: 1}}\n",
     "scene.yaml:2:18: render.frames: expected [first, last], e.g. [1, 48], or one frame, got a mapping"},
    {"ResolutionOtherForm", "keyray: 1\nrender: {resolution: 480*270}\n",
     "scene.yaml:2:22: render.resolution: expected [width, height] or WIDTHxHEIGHT, e.g. [640, 360] or 640x360, got 480*270"},
    {"ResolutionQuoted", "keyray: 1\nrender: {resolution: \"480x270\"}\n",
     "scene.yaml:2:22: render.resolution: expected [width, height] or WIDTHxHEIGHT, e.g. [640, 360] or 640x360, got \"480x270\""},
    {"ResolutionOneNumber", "keyray: 1\nrender: {resolution: [640]}\n",
     "scene.yaml:2:22: render.resolution: expected [width, height] or WIDTHxHEIGHT, e.g. [640, 360] or 640x360, got a list of 1"},
    {"ResolutionTooLarge", "keyray: 1\nrender: {resolution: 40000x270}\n",
     "scene.yaml:2:22: render.resolution: expected a size of 1 to 32768 pixels (--max-resolution), got 40000"},
    {"ResolutionZero", "keyray: 1\nrender: {resolution: 0x270}\n",
     "scene.yaml:2:22: render.resolution: expected a size of 1 to 32768 pixels (--max-resolution), got 0"},
    {"ResolutionItemTooLarge", "keyray: 1\nrender: {resolution: [640, 40000]}\n",
     "scene.yaml:2:28: render.resolution[1]: expected a size of 1 to 32768 pixels (--max-resolution), got 40000"},
    {"KeysNotAList", "keyray: 1\ncamera:\n  fov: {keys: 40}\n",
     "scene.yaml:3:15: camera.fov.keys: expected a list of keys [frame, value], got 40"},
    {"BoxSizeNotPositive", "keyray: 1\nobjects:\n  - {name: a, shape: {type: box, size: [1, -2, 1]}}\n",
     "scene.yaml:3:40: objects[0].shape.size: expected sizes > 0, got -2"},
    {"ArrayCountOutOfRange", "keyray: 1\nobjects:\n  - array: {count: [2, 0, 2]}\n    object: {name: a}\n",
     "scene.yaml:3:24: objects[0].array.count[1]: expected a whole number from 1 to 1000, got 0"},
    {"ArrayTooManyElements", "keyray: 1\nobjects:\n  - array: {count: [1000, 1, 1000]}\n    object: {name: a}\n",
     "scene.yaml:3:20: objects[0].array.count: expected at most 100,000 elements in all, got 1000000"},
    {"LastFrameBeforeFirst", "keyray: 1\nrender: {frames: [10, 5]}\n",
     "scene.yaml:2:23: render.frames[1]: the last frame 5 is before the first 10"},
};

INSTANTIATE_TEST_SUITE_P(Loader, LoaderErrors, testing::ValuesIn(kBadScenes),
                         [](const testing::TestParamInfo<BadScene>& param) { return std::string(param.param.label); });

TEST(LoaderErrors, DeepNesting) {
    // The root mapping and 127 lists are allowed; the 128th list is refused where it opens
    const std::string yaml = "keyray: 1\nx: " + std::string(200, '[') + std::string(200, ']') + "\n";
    try {
        parseScene(yaml, "scene.yaml", "/");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "scene.yaml:2:131: nesting deeper than 128 levels (--max-depth)");
    }
}

TEST(LoaderErrors, AliasBombIsRefusedQuickly) {
    // Ten levels of nine aliases each: 9^10 nodes if expanded; the text is small
    std::string yaml = "keyray: 1\nbomb:\n  a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
    for (int i = 1; i < 10; ++i) {
        const std::string prev = "*a" + std::to_string(i - 1);
        yaml += "  a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + prev;
        for (int j = 1; j < 9; ++j) yaml += ", " + prev;
        yaml += "]\n";
    }
    // Pad to about 1 MB with a long comment, as a hostile file would be
    yaml += "# " + std::string(1'000'000, 'x') + "\n";
    // Refused by the expansion budget while parsing (the message says so), not after expanding
    try {
        parseScene(yaml, "bomb.yaml", "/");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "bomb.yaml:9:17: the document expands to more than 1000000 nodes (aliases referring to aliases?)");
    }
}

TEST(LoaderErrors, MissingFileIsMissingInput) {
    try {
        loadScene("/nonexistent/scene.yaml");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/scene.yaml: no such file");
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
    }
}

}  // namespace
}  // namespace keyray::scene
