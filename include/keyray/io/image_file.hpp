#pragma once
/// \file
/// Writing image files so that a final file exists only when it is whole: the image goes to a
/// temporary file in the destination folder, which is renamed over the destination once complete.

#include <OpenImageIO/imagebuf.h>

#include <string>
#include <vector>

namespace keyray::io {

/// Writes \p image to \p path (format from the extension) through a temporary file and a rename.
/// Creates missing folders. \p pixelType is the file's pixel type (UINT8 for PNG, HALF for EXR);
/// \p channelFormats, when given, one per channel (EXR). Throws keyray::Error: CannotCreate when the
/// folder or file cannot be created, Io when writing fails.
void writeImageAtomically(const OIIO::ImageBuf& image, const std::string& path, OIIO::TypeDesc pixelType,
                          const std::vector<OIIO::TypeDesc>& channelFormats = {});

/// Creates the folder that will hold \p path, if missing. Throws keyray::Error (CannotCreate).
void createParentFolder(const std::string& path);

}  // namespace keyray::io
