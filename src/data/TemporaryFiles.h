#pragma once
// The temporaries this process writes before renaming them into place (nebula files,
// images, tables: "NAME.partial-PID", ".STEM.partial-PID.EXT"), and the removal of those that
// dead processes left behind.
//
// A SIGINT or SIGTERM must not leave them (a 256^3 `nebula gen` leaves 33 MB), so every writer
// registers its temporary here while it exists, and the signal handler (app/Interrupts.h)
// unlinks every registered path before it exits. That handler can only reach process-wide
// state, so the registry is the one piece of global mutable state in the project: a fixed
// array of fixed-size paths, written and read with atomics only, which is what an
// async-signal-safe handler may touch.

#include <functional>
#include <string>
#include <vector>

namespace nebula {

// Registers `path` for the lifetime of this object (move-only, RAII). A path too long for the
// registry's slots, or a full registry, is simply not registered: the next run's stale sweep
// (below) still removes it.
class TemporaryFileRegistration {
public:
    TemporaryFileRegistration() = default;
    explicit TemporaryFileRegistration(const std::string& path);
    ~TemporaryFileRegistration();
    TemporaryFileRegistration(TemporaryFileRegistration&& other) noexcept;
    TemporaryFileRegistration& operator=(TemporaryFileRegistration&& other) noexcept;
    TemporaryFileRegistration(const TemporaryFileRegistration&) = delete;
    TemporaryFileRegistration& operator=(const TemporaryFileRegistration&) = delete;

private:
    int _slot = -1;
};

// Unlinks every registered temporary; returns how many it unlinked. Async-signal-safe: only
// atomics and unlink(2).
int unlinkRegisteredTemporaries() noexcept;

// ".partial-<this process's id>": what every temporary's name carries.
std::string temporaryMarker();

// In `directory` (not below it): removes "*.partial-PID" and "*.partial-PID.EXT" files whose
// process PID no longer exists (kill(pid, 0) says ESRCH), i.e. what an interrupted or killed
// run left behind. Files of live processes (ours, another run writing now) are kept. Returns
// the paths removed.
std::vector<std::string> removeStaleTemporaries(const std::string& directory);

// Runs write(temporary) for a registered temporary beside `path` (same folder, so the rename is
// atomic), then renames it over `path`; on any failure the temporary is removed and nothing
// appears under `path`. Throws InputError when the rename fails.
void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write);

// `text` into `path` through writeAtomically; InputError naming `path` when it cannot be written.
void writeTextAtomically(const std::string& path, const std::string& text);

}  // namespace nebula
