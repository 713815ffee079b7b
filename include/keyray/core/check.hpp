#pragma once
/// \file
/// KEYRAY_DCHECK: checks of internal invariants, for debug and sanitizer builds.
///
/// A check states something that is true unless keyray itself has a bug (keys sorted after validation,
/// a segment search landing in its segment). Bad input is never checked this way: it is reported with
/// an error message in every build. When KEYRAY_DEBUG_CHECKS is defined (CMake defines it for Debug
/// builds and for every -DKEYRAY_SANITIZE build), a failing check prints
///     file:line: check failed: <expression>[: message]
/// to stderr and aborts. Otherwise a check compiles to nothing: the expression is not evaluated, but it
/// is still compiled (inside sizeof), so that a check cannot rot in release builds.

#include <cstdio>
#include <cstdlib>
#include <string>

namespace keyray::detail {

/// Reports a failed check and aborts; the macros call it only when a check fails.
[[noreturn]] inline void checkFailed(const char* file, int line, const char* expression, const char* message) {
    if (message != nullptr) std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, expression, message);
    else std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, expression);
    std::fflush(stderr);
    std::abort();
}

[[noreturn]] inline void checkFailed(const char* file, int line, const char* expression, const std::string& message) {
    checkFailed(file, line, expression, message.c_str());
}

/// Declared only: names the message's type inside sizeof, so that a compiled-out message is still
/// type-checked (a C string or std::string).
char checkMessageType(const char* message);
char checkMessageType(const std::string& message);

}  // namespace keyray::detail

#ifdef KEYRAY_DEBUG_CHECKS

/// Aborts with "file:line: check failed: cond" when \p cond is false.
#define KEYRAY_DCHECK(cond) \
    (static_cast<bool>(cond) ? static_cast<void>(0) : ::keyray::detail::checkFailed(__FILE__, __LINE__, #cond, nullptr))
/// As KEYRAY_DCHECK, with \p msg (a C string or std::string, evaluated only on failure) after the expression.
#define KEYRAY_DCHECK_MSG(cond, msg) \
    (static_cast<bool>(cond) ? static_cast<void>(0) : ::keyray::detail::checkFailed(__FILE__, __LINE__, #cond, (msg)))

#else

#define KEYRAY_DCHECK(cond) static_cast<void>(sizeof(static_cast<bool>(cond)))
#define KEYRAY_DCHECK_MSG(cond, msg) \
    static_cast<void>(sizeof(static_cast<bool>(cond)) + sizeof(::keyray::detail::checkMessageType(msg)))

#endif
