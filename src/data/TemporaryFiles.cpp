#include "data/TemporaryFiles.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "data/InputError.h"

namespace nebula {

namespace {

// A handful are open at once (a frame's PNG and EXR, a nebula file, a cache entry); 64 leaves
// room for threads. PATH_MAX-sized paths.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kRegistered = 2 };

struct Slot {
    std::atomic<int> state{kFree};
    char path[kPathBytes];
};

// Zero-initialised static storage: no constructor runs before a signal can arrive.
Slot g_slots[kSlots];

int registerPath(const std::string& path)
{
    if (path.empty() || path.size() >= kPathBytes) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!g_slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
        std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
        g_slots[i].state.store(kRegistered);  // only now may the handler read the path
        return i;
    }
    return -1;
}

}  // namespace

TemporaryFileRegistration::TemporaryFileRegistration(const std::string& path)
    : _slot(registerPath(path))
{
}

TemporaryFileRegistration::~TemporaryFileRegistration()
{
    if (_slot >= 0) g_slots[_slot].state.store(kFree);
}

TemporaryFileRegistration::TemporaryFileRegistration(TemporaryFileRegistration&& other) noexcept
    : _slot(other._slot)
{
    other._slot = -1;
}

TemporaryFileRegistration& TemporaryFileRegistration::operator=(
    TemporaryFileRegistration&& other) noexcept
{
    if (this != &other) {
        if (_slot >= 0) g_slots[_slot].state.store(kFree);
        _slot = other._slot;
        other._slot = -1;
    }
    return *this;
}

int unlinkRegisteredTemporaries() noexcept
{
    int removed = 0;
    for (Slot& slot : g_slots)
        if (slot.state.load() == kRegistered && ::unlink(slot.path) == 0) ++removed;
    return removed;
}

std::string temporaryMarker() { return ".partial-" + std::to_string(::getpid()); }

std::vector<std::string> removeStaleTemporaries(const std::string& directory)
{
    namespace fs = std::filesystem;
    std::vector<std::string> removed;
    std::error_code ec;
    fs::directory_iterator it(directory.empty() ? "." : directory, ec);
    if (ec) return removed;
    const std::string marker = ".partial-";
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec) break;
        const std::string name = it->path().filename().string();
        const std::size_t at = name.rfind(marker);
        if (at == std::string::npos) continue;
        // The digits after the marker, then the end or an extension (".partial-123.png").
        std::size_t end = at + marker.size();
        long long pid = 0;
        while (end < name.size() && name[end] >= '0' && name[end] <= '9' && pid < (1LL << 31))
            pid = pid * 10 + (name[end++] - '0');
        if (end == at + marker.size() || pid <= 0 || pid >= (1LL << 31)) continue;
        if (end != name.size() &&
            (name[end] != '.' || name.find_first_of("./", end + 1) != std::string::npos))
            continue;
        if (pid == ::getpid()) continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to tell)
        std::error_code typeError;
        if (!it->is_regular_file(typeError)) continue;
        if (fs::remove(it->path(), typeError)) removed.push_back(it->path().string());
    }
    return removed;
}

namespace {

std::string temporaryPathFor(const std::string& path)
{
    const std::filesystem::path target(path);
    // Same folder (so rename is atomic), hidden, unique per process, same extension (some
    // encoders choose by extension).
    return (target.parent_path() /
            ("." + target.stem().string() + temporaryMarker() + target.extension().string()))
        .string();
}

}  // namespace

void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& write)
{
    const std::string tmp = temporaryPathFor(path);
    const TemporaryFileRegistration registration(tmp);  // removed by a SIGINT/SIGTERM handler
    try {
        write(tmp);
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::remove(tmp.c_str());
        throw InputError("cannot write " + path + ": " + reason);
    }
}

void writeTextAtomically(const std::string& path, const std::string& text)
{
    writeAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        out.close();
        if (!out) throw InputError("cannot write " + path);
    });
}

}  // namespace nebula
