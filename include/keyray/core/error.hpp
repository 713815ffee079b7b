#pragma once
/// \file
/// The one exception type that crosses module boundaries: a message for the user and its kind, which
/// the command line maps to an exit code. Library code throws; it never exits.

#include <stdexcept>
#include <string>

namespace keyray {

enum class ErrorKind {
    Usage,         ///< a bad option or argument
    Data,          ///< invalid scene or input data
    MissingInput,  ///< an input file is missing or unreadable
    CannotCreate,  ///< an output file or folder cannot be created
    Io,            ///< reading or writing failed part-way
    Unavailable,   ///< a program keyray runs (ffmpeg) is not installed
    NotPermitted,  ///< a read or write outside the confinement folder (--confine)
    Internal,      ///< a bug, or a library failing unexpectedly
};

class Error : public std::runtime_error {
public:
    Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
    ErrorKind kind() const { return kind_; }

private:
    ErrorKind kind_;
};

}  // namespace keyray
