// Ctrl-C handling for long renders. While a ScopedInterruptHandler lives, the first SIGINT sets
// an atomic flag (pass it as RenderOptions::cancel: the renderer stops after the current pass
// and the tool writes what it has) and prints a one-line notice on stderr; a second SIGINT
// exits the process at once with status 130 (128 + SIGINT) without writing anything.
#pragma once

#include <atomic>
#include <csignal>

namespace pg {

class ScopedInterruptHandler {
public:
    // Installs the handler (sigaction) and clears the flag. Only one may live at a time;
    // constructing a second one while another lives throws std::logic_error.
    ScopedInterruptHandler();
    // Restores the SIGINT disposition that was in place before.
    ~ScopedInterruptHandler();
    ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
    ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

    // The flag the first SIGINT sets; valid while this object lives.
    const std::atomic<bool>* cancelFlag() const;
    // True once a SIGINT has arrived.
    bool interrupted() const;

private:
    struct sigaction previous_ {};
};

}  // namespace pg
