#pragma once
/// \file
/// The command-line front end. main() only forwards to run(); tests call run() directly.

#include <iosfwd>

namespace keyray::cli {

/// Process exit codes (sysexits.h values), documented in the README.
enum ExitCode : int {
    kExitOk = 0,
    kExitFailure = 1,         ///< a comparison failed (keyray compare)
    kExitNothingToDo = 3,     ///< keyray render --check: every frame of the task is up to date
    kExitUsage = 64,          ///< bad command line
    kExitDataError = 65,      ///< invalid scene or input data
    kExitNoInput = 66,        ///< an input file is missing or unreadable
    kExitUnavailable = 69,    ///< a program keyray runs (ffmpeg) is missing
    kExitSoftware = 70,       ///< internal error
    kExitCannotCreate = 73,   ///< an output file cannot be created
    kExitIoError = 74,        ///< reading or writing failed part-way
    kExitStoppedToResume = 75,  ///< stopped by SIGUSR1 after a whole frame: run again (requeue) to finish
    kExitNoPermission = 77,   ///< a read or write outside the confinement folder (--confine)
};

/// Runs the keyray command line. Normal output goes to \p out, diagnostics to \p err.
int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace keyray::cli
