#include "app/Interrupts.h"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstring>

#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

void writeText(const char* text) noexcept
{
    size_t left = std::strlen(text);
    while (left > 0) {
        const ssize_t n = ::write(STDERR_FILENO, text, left);
        if (n <= 0) return;
        text += n;
        left -= size_t(n);
    }
}

extern "C" void onInterrupt(int signal)
{
    const int removed = unlinkRegisteredTemporaries();
    // No std::string, no printf: only write(2) of fixed text is safe here.
    writeText(signal == SIGINT ? "\nnebula: interrupted (SIGINT)"
                               : "\nnebula: terminated (SIGTERM)");
    writeText(removed > 0 ? "; removed the temporary files being written, complete outputs kept\n"
                          : "; complete outputs kept\n");
    ::_exit(128 + signal);
}

}  // namespace

void installInterruptHandlers()
{
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    // A second signal while the handler runs waits: the first one is already finishing up.
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    action.sa_flags = 0;
    for (int signal : {SIGINT, SIGTERM}) {
        struct sigaction previous {};
        // A shell starts background jobs with SIGINT ignored; that choice is the user's.
        if (::sigaction(signal, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN)
            continue;
        ::sigaction(signal, &action, nullptr);
    }
}

}  // namespace nebula
