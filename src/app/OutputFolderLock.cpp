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
    // The folder itself is locked (Linux flocks directories): no lock file is left behind, so a
    // failed render leaves its folder as it found it, and there is no file to race on.
    _fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (_fd < 0)
        throw InputError("cannot lock output folder " + directory + ": " + std::strerror(errno));
    if (::flock(_fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        ::close(_fd);
        _fd = -1;
        if (error == EWOULDBLOCK)
            throw InputError("output folder " + directory +
                             " is in use by another nebula render; wait for it or choose another --out");
        throw InputError("cannot lock output folder " + directory + ": " + std::strerror(error));
    }
}

OutputFolderLock::~OutputFolderLock()
{
    if (_fd >= 0)
        ::close(_fd);  // releases the flock
}

}  // namespace nebula
