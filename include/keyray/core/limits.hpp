#pragma once
/// \file
/// Resource ceilings that the command line's global options set (docs/SECURITY.md, "Limits"): the
/// largest frame side and the deepest YAML nesting, checked before anything of that size is allocated.
/// Like the confinement folder, they are set once per command (keyray::cli::run) and read where the
/// scene is parsed; without the options they keep their defaults.

namespace keyray {

struct ResourceLimits {
    static constexpr int kDefaultMaxResolution = 32768, kDefaultMaxNesting = 128;
    int maxResolution = kDefaultMaxResolution;  ///< --max-resolution: the most pixels a frame may have on a side
    int maxNesting = kDefaultMaxNesting;        ///< --max-depth: the deepest nesting of a YAML scene file
};

/// The limits in force (the defaults until setResourceLimits is called).
const ResourceLimits& resourceLimits();

/// Sets the limits for what follows (keyray::cli::run sets them for each command it runs).
void setResourceLimits(const ResourceLimits& limits);

}  // namespace keyray
