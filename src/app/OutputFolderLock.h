#pragma once
// An exclusive lock on a render's output folder (flock on the folder itself), so that two
// `nebula render` into one folder cannot interleave their frames. Non-blocking: the second render
// is refused (InputError, exit 2) instead of waiting. The kernel drops the lock when the process
// ends, however it ends (SIGKILL included), so nothing stale ever blocks a later render.

#include <string>

namespace nebula {

class OutputFolderLock {
public:
    // Throws InputError naming the folder when another process holds the lock, or when the
    // folder cannot be opened.
    explicit OutputFolderLock(const std::string& directory);
    ~OutputFolderLock();
    OutputFolderLock(const OutputFolderLock&) = delete;
    OutputFolderLock& operator=(const OutputFolderLock&) = delete;

private:
    int _fd = -1;
};

}  // namespace nebula
