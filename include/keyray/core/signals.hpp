#pragma once
/// \file
/// Stopping on SIGINT and SIGTERM between units of work instead of dying mid-write: while a
/// StopOnSignals guard lives, the first SIGINT or SIGTERM only records itself; the work checks
/// stopSignal() between tiles and frames, finishes or removes what it is writing, and returns
/// 128 + the signal (130, 143). A second signal of the same kind kills at once (the default action),
/// for a user who does not want to wait; what that leaves behind is a stale temporary file, which
/// the next run removes. SIGUSR1 is gentler: it is recorded apart (finishSignal()), and the work
/// finishes the frame it renders before it stops.

namespace keyray {

/// Installs the handlers for its lifetime and restores the earlier ones afterwards; clears the
/// recorded signal when it is made. Nestable: a guard made while another lives does nothing, so a
/// signal that came earlier (while the scene was read, under keyray::cli::run's guard) stays recorded.
/// Made and destroyed on the main thread only.
class StopOnSignals {
public:
    StopOnSignals();
    ~StopOnSignals();
    StopOnSignals(const StopOnSignals&) = delete;
    StopOnSignals& operator=(const StopOnSignals&) = delete;
};

/// The signal received since the guard was made (SIGINT, SIGTERM), or 0.
int stopSignal();

/// SIGUSR1 when it was received since the guard was made (finish the current frame, then stop), or 0.
int finishSignal();

/// While it lives, a child's exit status waits for waitpid: a SIGCHLD that whoever started keyray set
/// to SIG_IGN (inherited through exec) makes the kernel reap children itself, and waitpid then fails
/// with ECHILD, the status lost (an ffmpeg that failed would pass for one that succeeded). The guard
/// sets SIGCHLD to its default action where it was ignored, and puts it back afterwards.
class KeepChildStatus {
public:
    KeepChildStatus();
    ~KeepChildStatus();
    KeepChildStatus(const KeepChildStatus&) = delete;
    KeepChildStatus& operator=(const KeepChildStatus&) = delete;

private:
    bool changed_ = false;
};

}  // namespace keyray
