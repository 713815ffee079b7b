#pragma once
/// \file
/// Model files through Assimp: FBX, Collada (DAE), PLY, STL, 3DS and the other formats Assimp 5.2 reads
/// (everything but .obj, .bpt, .gltf and .glb, which keyray reads itself). Two ways in, as for OBJ and
/// glTF: the whole file as one mesh (a `mesh` shape: every node's meshes at rest, in the file's root
/// space), or the file's node hierarchy as objects with its node animation as channels (`model:` on an
/// object). Both honour the file's declared up axis and unit (Collada's <up_axis> and <unit> are applied
/// by Assimp; FBX's UpAxis, FrontAxis, CoordAxis and UnitScaleFactor by keyray: Y up, metres).

#include <keyray/scene/mesh_files.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <string>
#include <vector>

namespace keyray::scene {

/// Limits of the child process that parses a model through Assimp before keyray imports it (a crash,
/// hang or memory blow-up inside Assimp ends the child, and the file gets a "cannot be read" error).
struct ImporterLimits {
    double cpuSeconds = 60;  ///< CPU time of the child's parse
    double memoryBytes = 0;  ///< address space the child may add (render --max-memory); 0: the machine's memory. Not under the sanitizers
};

/// Sets the limits for the imports that follow (keyray render sets memoryBytes from --max-memory).
void setImporterLimits(const ImporterLimits& limits);

/// The limits in force.
const ImporterLimits& currentImporterLimits();

/// True when keyray reads \p path through Assimp: its extension is one Assimp knows and not .obj, .bpt,
/// .gltf or .glb.
bool isAssimpFormat(const std::string& path);

/// The whole file as one mesh, in keyray's axes (Y up, metres): every node's meshes with the node's rest
/// transform applied; the file's normals, else normals as \p smoothing says (flat, or smooth up to its
/// angle); UV sets 0 and 1 (v down, as glTF), vertex colours, tangents; its materials as pbr materials
/// (parts per material, as an OBJ's). Throws keyray::Error: MissingInput, or Data "<file>: <what>".
std::shared_ptr<const MeshData> loadAssimpMesh(const std::string& path, const shapes::Smoothing& smoothing = {});

/// The objects of the file's node hierarchy (named PREFIX/NODE, parented under \p parentIndex, numbered
/// from \p firstIndex), as importGltf makes them: each node an empty with its rest transform, each of its
/// meshes a child `PREFIX/NODE#mesh` (`#0`, `#1`, ... for several) with a mesh shape and its material.
/// \p animation picks the clip whose node animation becomes channels: empty for the file's first,
/// "none" for none, else a clip's name (an unknown name is an error listing the clips). Times are
/// seconds (the clip's ticks over its ticks per second). Throws keyray::Error.
std::vector<ObjectDesc> importAssimp(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex,
                                     const std::string& animation = "");

/// A clip of a model file: its name and length in seconds.
struct ModelClip {
    std::string name;
    double seconds = 0;
};

/// The clips of a file read through Assimp, in the file's order. Throws keyray::Error.
std::vector<ModelClip> assimpClips(const std::string& path);

/// \p mesh turned so that its axis \p up ("x", "y", "z", "-x", "-y", "-z") points along +Y, as the
/// object key `up:` and `keyray turntable --up` turn a model; its parts turned alike.
std::shared_ptr<const MeshData> uprightMesh(const std::shared_ptr<const MeshData>& mesh, const std::string& up);

/// Degrees about X, Y, Z (applied X, then Y, then Z, as the scene format does) that turn \p up to +Y.
glm::dvec3 uprightRotation(const std::string& up);

}  // namespace keyray::scene
