#pragma once
/// \file
/// Where keyray may read and write: the containment of a model's references in the model's folder tree,
/// and the process-wide confinement of `--confine DIR` (KEYRAY_CONFINE). Every check is made on the
/// resolved path (symlinks, `..` and absolute paths resolved), before the file is opened.
/// docs/SECURITY.md states the rules.

#include <string>

namespace keyray {

/// Resolves \p reference, a file that the model file \p modelFile refers to (a glTF buffer or image URI,
/// an OBJ's material library, a texture), relative to the model's folder, and returns the path to open.
/// The resolved file must lie inside the model's folder tree: a reference that leaves it (`..`, an
/// absolute path, a symlink pointing out) is an Error (Data, exit 65) naming the reference, as
/// "MODEL: WHAT 'REFERENCE' is outside the model's folder (references stay inside it)". A reference to
/// a file that does not exist or cannot be read is an Error (MissingInput, 66). Then checkRead.
std::string resolveModelReference(const std::string& modelFile, const std::string& reference, const std::string& what);

/// True when \p path, resolved, lies inside the folder \p root, resolved (or is it).
bool isInsideFolder(const std::string& path, const std::string& root);

/// Confines every read and write of this process to \p folder (an existing folder), as `--confine`
/// does; an empty string lifts the confinement. Set once by the command line before any work.
/// Throws Error (MissingInput) when the folder does not exist.
void setConfinement(const std::string& folder);

/// The resolved confinement folder, or empty when there is none.
const std::string& confinement();

/// Allows writes into \p folder (resolved) under the confinement too, and reads of what is there: the
/// command line's own `-o`, which is the user's choice rather than the scene's.
void allowWrites(const std::string& folder);

/// Refuses to read \p path when it lies outside the confinement: Error (NotPermitted, exit 77)
/// "PATH: outside the confinement folder DIR (--confine)".
void checkRead(const std::string& path);

/// The same for a file about to be written (or a folder about to be created).
void checkWrite(const std::string& path);

/// The checks before reading an input file: checkRead, then it must exist (MissingInput "PATH: no such
/// file"), be a regular file (MissingInput "PATH: is a folder, not a file", or "is not a regular file"
/// for devices and pipes) and be readable (MissingInput "PATH: cannot be read: REASON").
void requireReadableFile(const std::string& path);

}  // namespace keyray
