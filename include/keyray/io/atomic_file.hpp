#pragma once
/// \file
/// Files that exist only when whole: bytes go to an exclusively created, unpredictably named
/// temporary file beside the destination, are written with checked write(2) calls and fsync'd, then
/// renamed over the destination, and the folder is fsync'd. Any failure removes the temporary file
/// and leaves the destination as it was.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace keyray::io {

/// Writes \p size bytes to \p path as above. Throws keyray::Error: CannotCreate when the temporary
/// file cannot be created (missing folder, permissions), Io when writing, syncing, closing or the
/// rename fails (a full disk, a file size limit, a directory in the way).
void writeFileAtomically(const std::string& path, const void* data, std::size_t size);

/// The temporary file name keyray uses for \p path: ".NAME.tmpPID-RANDOM.EXT" in the same folder
/// (the extension kept, so tools see the format). RANDOM is 16 hex digits from getrandom(2).
std::string temporaryPath(const std::string& path);

/// Removes the temporary files that earlier keyray runs left for the frames of \p pattern (a '#'
/// pattern, normalised) in its folder: only regular files whose names are keyray's temporary names
/// for a frame of that pattern, and only when the process that made one is gone or the file is
/// older than \p minimumAgeSeconds (a live run's temporary exists only while it writes one frame,
/// which takes far less). Returns the removed paths; a missing folder is not an error.
std::vector<std::string> removeStaleTemporaries(const std::string& pattern, double minimumAgeSeconds = 60);

/// For tests: called after the temporary file is written and synced, just before the rename.
void setBeforeRenameHookForTesting(std::function<void(const std::string& temporary)> hook);

}  // namespace keyray::io
