#include "app/OutputFolderLock.h"

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "app/ExitCodes.h"

namespace nebula {

OutputFolderLock::OutputFolderLock(const std::string& directory)
{
    const std::string path = directory + "/" + kFileName;
    _fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (_fd < 0)
        throw InputError("cannot lock output folder " + directory + ": " + path + ": " + std::strerror(errno));
    if (::flock(_fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        char holder[32] = {};
        const ssize_t n = ::pread(_fd, holder, sizeof holder - 1, 0);
        ::close(_fd);
        _fd = -1;
        if (error == EWOULDBLOCK) {
            std::string pid = n > 0 ? std::string(holder, size_t(n)) : "";
            pid.erase(pid.find_last_not_of(" \n") + 1);
            throw InputError("output folder " + directory + " is in use by another nebula render" +
                             (pid.empty() ? "" : " (pid " + pid + ")") + "; wait for it or choose another --out");
        }
        throw InputError("cannot lock output folder " + directory + ": " + std::strerror(error));
    }
    // The holder's pid, for the refusal's message only: the lock itself is the flock.
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(_fd, 0) == 0)
        (void)!::pwrite(_fd, pid.data(), pid.size(), 0);
}

OutputFolderLock::~OutputFolderLock()
{
    if (_fd >= 0)
        ::close(_fd);  // releases the flock
}

}  // namespace nebula
