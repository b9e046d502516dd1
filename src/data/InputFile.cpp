#include "data/InputFile.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace nebula {

namespace {

std::string describeType(mode_t mode)
{
    if (S_ISREG(mode)) return std::string();
    const char* kind = S_ISDIR(mode)    ? "a directory"
                       : S_ISFIFO(mode) ? "a FIFO (named pipe)"
                       : S_ISSOCK(mode) ? "a socket"
                       : S_ISCHR(mode)  ? "a character device"
                       : S_ISBLK(mode)  ? "a block device"
                                        : "not a plain file";
    return std::string("is ") + kind + ", not a regular file";
}

}  // namespace

std::string regularFileProblem(const std::string& path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return path + ": cannot open (" + std::strerror(errno) + ")";
    const std::string type = describeType(st.st_mode);
    return type.empty() ? type : path + ": cannot open: " + type;
}

std::string nonRegularFileProblem(const std::string& path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return std::string();
    return describeType(st.st_mode);
}

}  // namespace nebula
