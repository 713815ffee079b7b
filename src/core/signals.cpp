#include <keyray/core/signals.hpp>

#include <csignal>

namespace keyray {
namespace {

// A signal handler can only reach the program through a global; it is a sig_atomic_t, written by
// the handler and read between tiles
volatile std::sig_atomic_t receivedSignal = 0;
struct sigaction previousInt, previousTerm;

extern "C" void recordSignal(int signal) { receivedSignal = signal; }

}  // namespace

StopOnSignals::StopOnSignals() {
    receivedSignal = 0;
    struct sigaction action {};
    action.sa_handler = recordSignal;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: the second signal has the default action; SA_RESTART: a write in progress goes on
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &action, &previousInt);
    sigaction(SIGTERM, &action, &previousTerm);
}

StopOnSignals::~StopOnSignals() {
    sigaction(SIGINT, &previousInt, nullptr);
    sigaction(SIGTERM, &previousTerm, nullptr);
}

int stopSignal() { return receivedSignal; }

}  // namespace keyray
