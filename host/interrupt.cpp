#include "host/interrupt.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pg {
namespace {

// Signal handlers may only touch lock-free atomics (and call async-signal-safe functions).
std::atomic<bool> gInterruptRequested{false};
std::atomic<bool> gHandlerInstalled{false};
static_assert(std::atomic<bool>::is_always_lock_free, "SIGINT flag must be lock-free");

void writeToStderr(const char* message) {
    // write(2) is async-signal-safe; stdio is not. A short write is acceptable for a notice.
    ssize_t ignored = write(STDERR_FILENO, message, std::strlen(message));
    (void)ignored;
}

extern "C" void handleInterrupt(int) {
    if (gInterruptRequested.exchange(true)) {
        writeToStderr("\nrender: interrupted again, exiting without writing\n");
        _exit(128 + SIGINT);
    }
    writeToStderr(
        "\nrender: interrupted, finishing the current pass and writing what is done "
        "(Ctrl-C again to quit at once)\n");
}

}  // namespace

ScopedInterruptHandler::ScopedInterruptHandler() {
    if (gHandlerInstalled.exchange(true)) {
        throw std::logic_error("ScopedInterruptHandler: a handler is already installed");
    }
    gInterruptRequested.store(false);
    struct sigaction action {};
    action.sa_handler = handleInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    if (sigaction(SIGINT, &action, &previous_) != 0) {
        gHandlerInstalled.store(false);
        throw std::runtime_error(std::string("cannot install the SIGINT handler: ") +
                                 std::strerror(errno));
    }
}

ScopedInterruptHandler::~ScopedInterruptHandler() {
    sigaction(SIGINT, &previous_, nullptr);
    gHandlerInstalled.store(false);
}

const std::atomic<bool>* ScopedInterruptHandler::cancelFlag() const { return &gInterruptRequested; }

bool ScopedInterruptHandler::interrupted() const { return gInterruptRequested.load(); }

}  // namespace pg
