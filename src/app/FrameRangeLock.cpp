#include "app/FrameRangeLock.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "app/ExitCodes.h"

namespace nebula {

namespace {

// Whether `fd` is still the file named `path`: a render that removed the lock file (below) may
// have done so between our open and our lock.
bool stillNamed(int fd, const std::string& path)
{
    struct stat opened {
    }, named{};
    return ::fstat(fd, &opened) == 0 && ::stat(path.c_str(), &named) == 0 &&
           opened.st_dev == named.st_dev && opened.st_ino == named.st_ino;
}

}  // namespace

FrameRangeLock::FrameRangeLock(const std::string& directory, const std::string& stem, int first,
                               int last)
    : _path((std::filesystem::path(directory) / ("." + stem + ".lock")).string())
{
    const std::string frames = first == last
                                   ? "frame " + std::to_string(first)
                                   : "frames " + std::to_string(first) + "-" + std::to_string(last);
    for (;;) {
        _fd = ::open(_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (_fd < 0)
            throw InputError("cannot lock frames in output folder " + directory + ": " + _path +
                             ": " + std::strerror(errno));
        // One byte per frame number: overlapping frame ranges are overlapping byte ranges.
        struct flock range {};
        range.l_type = F_WRLCK;
        range.l_whence = SEEK_SET;
        range.l_start = first;
        range.l_len = off_t(last) - first + 1;
        if (::fcntl(_fd, F_OFD_SETLK, &range) != 0) {
            const int error = errno;
            ::close(_fd);
            _fd = -1;
            if (error == EAGAIN || error == EACCES)
                throw InputError(
                    "output folder " + directory + ": " + frames + " of " + stem +
                    " overlap a nebula render running into it; wait for it, render other "
                    "--frames, or choose another --out");
            throw InputError("cannot lock " + frames + " in " + _path + ": " +
                             std::strerror(error));
        }
        if (stillNamed(_fd, _path)) return;
        ::close(_fd);  // removed under us: lock the file that has the name now
        _fd = -1;
    }
}

FrameRangeLock::~FrameRangeLock()
{
    if (_fd < 0) return;
    // The last holder removes the file, so a finished or failed render leaves its folder as it
    // found it: it may when it can lock the whole file, i.e. no other render holds any frame. A
    // render that opened the file meanwhile sees it unlinked after locking and starts over.
    struct flock whole {};
    whole.l_type = F_WRLCK;
    whole.l_whence = SEEK_SET;
    if (::fcntl(_fd, F_OFD_SETLK, &whole) == 0 && stillNamed(_fd, _path)) ::unlink(_path.c_str());
    ::close(_fd);  // releases the record lock
}

}  // namespace nebula
