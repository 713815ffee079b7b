#include <keyray/core/limits.hpp>

namespace keyray {
namespace {

// Set by the command line before a command runs, only read afterwards
ResourceLimits limitsInForce;

}  // namespace

const ResourceLimits& resourceLimits() { return limitsInForce; }

void setResourceLimits(const ResourceLimits& limits) { limitsInForce = limits; }

}  // namespace keyray
