#pragma once
/// \file
/// Small text helpers shared by the loader and the command line.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace keyray {

/// Levenshtein distance between two strings.
std::size_t editDistance(std::string_view a, std::string_view b);

/// The candidate closest to \p word when it is close enough to be a likely typo (at most 2 edits, and
/// fewer than half the word's length), else nullopt.
std::optional<std::string> closest(std::string_view word, const std::vector<std::string_view>& candidates);

/// The extension of \p path, lower case, with its dot (".png"); empty when there is none.
std::string lowerExtension(const std::string& path);

/// An image size written WIDTHxHEIGHT ("640x360", as `--resolution` and the scene's `resolution`
/// take it): the two whole numbers (up to 5 digits each), or nullopt for text of another form. The
/// caller checks the range.
std::optional<std::pair<int, int>> parseWidthHeight(std::string_view text);

/// \p text with every control character and byte outside printable ASCII written as \xNN (newlines
/// and tabs kept when \p keepLines), so that a message never sends raw bytes or escape sequences to a
/// terminal.
std::string escapeControl(std::string_view text, bool keepLines = false);

/// What a message may quote of text read from a file: at most \p maxLength characters (20), escaped, in
/// quotes, with "..." when cut ("'3 3 x'"); a line holding a NUL byte or another control character is
/// "binary data" and nothing of it is quoted.
std::string excerpt(std::string_view text, std::size_t maxLength = 20);

/// The shortest decimal text that reads back as exactly \p value.
std::string formatNumber(double value);

}  // namespace keyray
