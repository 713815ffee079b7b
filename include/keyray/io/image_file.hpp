#pragma once
/// \file
/// Writing image files so that a final file exists only when it is whole (see atomic_file.hpp), and
/// reading back the metadata keyray records in its frames.

#include <keyray/core/view_transform.hpp>

#include <OpenImageIO/imagebuf.h>

#include <glm/vec3.hpp>

#include <map>
#include <string>
#include <vector>

namespace keyray::io {

/// Writes \p image to \p path (format from the extension): encoded into memory by OpenImageIO, then
/// written with writeFileAtomically. Creates missing folders. \p pixelType is the file's pixel type
/// (UINT8 for PNG, HALF for EXR); \p channelFormats, when given, one per channel (EXR); \p metadata
/// are string attributes stored beside the pixels (PNG text chunks, EXR header attributes). Throws
/// keyray::Error: Usage for an unknown extension, CannotCreate when the folder or file cannot be
/// created, Io when writing fails; the file at \p path is then unchanged.
void writeImageAtomically(const OIIO::ImageBuf& image, const std::string& path, OIIO::TypeDesc pixelType,
                          const std::vector<OIIO::TypeDesc>& channelFormats = {},
                          const std::map<std::string, std::string>& metadata = {});

/// The 8-bit display image of a linear RGB image (its first three channels): each pixel through the view
/// transform of \p view, then quantised with the position-hashed triangular dither (quantiseDithered),
/// tagged sRGB. Deterministic: the same pixels give the same bytes on any machine and thread count.
OIIO::ImageBuf displayImage(const OIIO::ImageBuf& linear, const ViewSettings& view);

/// A float RGB image of \p width x \p height from \p rgb, row by row from the top.
OIIO::ImageBuf rgbImage(const std::vector<glm::vec3>& rgb, int width, int height);

/// Creates the folder that will hold \p path, if missing. Throws keyray::Error (CannotCreate).
void createParentFolder(const std::string& path);

/// What is at a frame's path, for deciding whether it is finished.
struct ExistingImage {
    enum class State {
        Missing,     ///< nothing there
        NotAFile,    ///< a folder, a symbolic link, a device...: never a finished frame
        Unreadable,  ///< a file that does not decode completely (0 bytes, truncated, not an image)
        Image,       ///< a complete image; \p attribute holds the requested attribute ("" if absent)
    };
    State state = State::Missing;
    std::string what;       ///< NotAFile: "a folder", "a symbolic link", ...; Unreadable: the reader's message
    std::string attribute;  ///< Image: the value of the requested string attribute, or empty
};

/// An image's first three channels as linear float RGB, row by row from the top (a one-channel image
/// read as grey).
struct FloatImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  ///< width x height x 3
};

/// Reads \p path as linear float RGB: float and half images as stored, 8- and 16-bit ones (PNG, JPEG)
/// decoded from sRGB unless the file says it is linear. Throws keyray::Error: MissingInput when the file
/// is missing or cannot be opened or decoded.
FloatImage readFloatRgb(const std::string& path);

/// Whether \p path is a PNG (by its signature) cut short: its last 12 bytes are not the IEND chunk. Told
/// before libpng sees the file, whose error path (a longjmp through OpenImageIO) leaks.
bool isTruncatedPng(const std::string& path);

/// Looks at \p path without following a symbolic link; with \p decode, reads every pixel so that a
/// truncated file counts as Unreadable. Returns the string attribute \p attribute of a readable image.
ExistingImage inspectImage(const std::string& path, const std::string& attribute, bool decode = true);

}  // namespace keyray::io
