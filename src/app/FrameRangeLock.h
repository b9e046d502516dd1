#pragma once
// A lock on the frames a `nebula render` is writing: byte range [first, last] of a hidden lock
// file per scene stem in the output folder (DIR/.STEM.lock), taken with open-file-description
// record locks (F_OFD_SETLK). Two renders of overlapping frames of one scene into one folder
// cannot interleave (the second is refused, InputError, exit 2, instead of waiting), while the
// tasks of a render farm that split a sequence by frame ranges share the folder freely.
//
// Record locks rather than flock: flock is whole-file only, and over NFS (the shared filesystem
// of a cluster) Linux emulates it with a whole-file record lock anyway, so disjoint ranges of
// different nodes would block each other. The kernel (or the NFS lock manager) drops the lock
// when the process ends, however it ends (SIGKILL included). The last render to let go removes
// the empty lock file (safely: see the destructor); one killed leaves it, and the next reuses it.

#include <string>

namespace nebula {

class FrameRangeLock {
public:
    // Throws InputError naming the folder and the frames when another process holds any of
    // them, or when the lock file cannot be created.
    FrameRangeLock(const std::string& directory, const std::string& stem, int first, int last);
    ~FrameRangeLock();
    FrameRangeLock(const FrameRangeLock&) = delete;
    FrameRangeLock& operator=(const FrameRangeLock&) = delete;

private:
    std::string _path;
    int _fd = -1;
};

}  // namespace nebula
