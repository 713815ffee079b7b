#include <keyray/core/signals.hpp>

#include <csignal>

namespace keyray {
namespace {

// A signal handler can only reach the program through a global; it is a sig_atomic_t, written by
// the handler and read between tiles
volatile std::sig_atomic_t receivedSignal = 0, receivedFinish = 0;
struct sigaction previousInt, previousTerm, previousUsr1;
// Guards alive now: only the outermost installs, clears and restores (keyray::cli::run makes one first
// thing, before the scene is read; the render loop and video encoding make their own inside it)
int guardsAlive = 0;

extern "C" void recordSignal(int signal) { receivedSignal = signal; }
extern "C" void recordFinish(int signal) { receivedFinish = signal; }

}  // namespace

StopOnSignals::StopOnSignals() {
    if (guardsAlive++ > 0) return;
    receivedSignal = 0;
    receivedFinish = 0;
    struct sigaction action {};
    action.sa_handler = recordSignal;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: the second signal has the default action; SA_RESTART: a write in progress goes on
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &action, &previousInt);
    sigaction(SIGTERM, &action, &previousTerm);
    // SIGUSR1 (Slurm's --signal before a time limit) only asks to stop after the current frame; a
    // second one asks the same again, so it keeps its handler
    struct sigaction finish {};
    finish.sa_handler = recordFinish;
    sigemptyset(&finish.sa_mask);
    finish.sa_flags = SA_RESTART;
    sigaction(SIGUSR1, &finish, &previousUsr1);
}

StopOnSignals::~StopOnSignals() {
    if (--guardsAlive > 0) return;
    sigaction(SIGINT, &previousInt, nullptr);
    sigaction(SIGTERM, &previousTerm, nullptr);
    sigaction(SIGUSR1, &previousUsr1, nullptr);
}

int stopSignal() { return receivedSignal; }

int finishSignal() { return receivedFinish; }

KeepChildStatus::KeepChildStatus() {
    struct sigaction previous {};
    if (sigaction(SIGCHLD, nullptr, &previous) != 0 || previous.sa_handler != SIG_IGN) return;
    struct sigaction action {};
    action.sa_handler = SIG_DFL;
    sigemptyset(&action.sa_mask);
    changed_ = sigaction(SIGCHLD, &action, nullptr) == 0;
}

KeepChildStatus::~KeepChildStatus() {
    if (!changed_) return;
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGCHLD, &ignore, nullptr);
}

}  // namespace keyray
