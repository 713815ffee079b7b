#pragma once
/// \file
/// Image sequences: frame selections ("1-96:2,100") and frame file names ("frame_####.png").

#include <map>
#include <string>
#include <vector>

namespace keyray::io {

/// Parses a frame selection: comma-separated items, each a frame "N", a range "A-B" or "A..B"
/// (Blender's spelling), or a range with a step "A-B:S". Frames are returned sorted, without
/// duplicates. Numbers outside int are refused, never wrapped. Throws keyray::Error (Usage).
std::vector<int> parseFrameSelection(const std::string& text);

/// The file name of \p frame in \p pattern: the last run of '#' becomes the zero-padded frame number
/// (Blender's convention); a pattern without '#' gets "_####" before its extension.
std::string framePath(const std::string& pattern, int frame);

/// The pattern with the '#' convention applied (a pattern without '#' gets "_####").
std::string normalisePattern(const std::string& pattern);

/// True for a folder or a path whose file name has a '#' run: a sequence rather than one image.
bool isSequence(const std::string& spec);

/// Frame number -> file of a sequence: a folder (every image in it, numbered by the last run of digits
/// in its name) or a '#' pattern (the run stands for a number of at least that many digits). Hidden
/// files (keyray's temporaries) are left out. Throws keyray::Error (MissingInput) for a missing folder.
std::map<int, std::string> listSequence(const std::string& spec);

/// The width of a sequence's frame numbers, for naming files that go with it (diff_0007.png): a
/// pattern's '#' run, or for a folder the fewest digits among its images' numbers (1 when empty).
int sequencePadding(const std::string& spec);

}  // namespace keyray::io
