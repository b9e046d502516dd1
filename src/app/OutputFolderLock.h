#pragma once
// An exclusive lock on a render's output folder (DIR/.nebula-render.lock, flock), so that two
// `nebula render` into one folder cannot interleave their frames. Non-blocking: the second render
// is refused (InputError, exit 2) instead of waiting. The kernel drops the lock when the process
// ends, however it ends (SIGKILL included), so a stale lock file never blocks a later render.

#include <string>

namespace nebula {

class OutputFolderLock {
public:
    // Throws InputError naming the folder (and the holder's pid when it wrote one) when another
    // process holds the lock, or when the lock file cannot be made.
    explicit OutputFolderLock(const std::string& directory);
    ~OutputFolderLock();
    OutputFolderLock(const OutputFolderLock&) = delete;
    OutputFolderLock& operator=(const OutputFolderLock&) = delete;

    static constexpr const char* kFileName = ".nebula-render.lock";

private:
    int _fd = -1;
};

}  // namespace nebula
