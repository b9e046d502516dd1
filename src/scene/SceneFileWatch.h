#pragma once
// Watches the scene file a viewer shows, so that an edit saved in another program shows in the
// window (`nebula view`, issue 18): poll() says when the file's text differs from the text last
// taken. The file is stat'ed at most every `interval` and read only when its time or size
// changed and then stayed the same for one more interval: an editor that truncates and then
// writes (or writes a temporary and renames it) is read once it is done, not half-written. A
// missing file, or one that is not a regular file, is no change (a rename-over save makes it
// absent for a moment). The text is
// read to 16 MiB and a byte: SceneLoader refuses a larger file, it need not be read whole.

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

namespace nebula {

class SceneFileWatch {
public:
    using Clock = std::chrono::steady_clock;

    SceneFileWatch(std::string path, std::string knownText,
                   Clock::duration interval = std::chrono::milliseconds(250));

    const std::string& path() const { return _path; }

    // The file's text when it changed since the text last taken (or given), else nothing.
    std::optional<std::string> poll(Clock::time_point now = Clock::now());
    // The text now, taken whether it changed or not (a reload asked for by the user): "" for a
    // missing file or one that is not a regular file (never opened: a FIFO would block), which
    // the loader then refuses with its message.
    std::string take();

private:
    struct Stamp {
        std::filesystem::file_time_type time{};
        std::uintmax_t size = 0;
        bool operator==(const Stamp& o) const { return time == o.time && size == o.size; }
        bool operator!=(const Stamp& o) const { return !(*this == o); }
    };
    std::optional<Stamp> stamp() const;

    std::string _path, _known;
    Clock::duration _interval;
    Clock::time_point _lastCheck{};
    std::optional<Stamp> _seen;     // the stamp of the text last taken
    std::optional<Stamp> _pending;  // a new stamp seen once, read when it holds
};

}  // namespace nebula
