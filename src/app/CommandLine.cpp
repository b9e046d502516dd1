#include "app/CommandLine.h"

#include <fstream>
#include <iterator>

namespace nebula {

std::string currentCommandLine()
{
    // Linux: NUL-separated arguments.
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string line, arg;
    auto flush = [&] {
        const bool plain =
            !arg.empty() &&
            arg.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                std::string::npos;
        std::string quoted = plain ? arg : "'";
        if (!plain) {
            for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
            quoted += "'";
        }
        line += (line.empty() ? "" : " ") + quoted;
        arg.clear();
    };
    for (char c : all) {
        if (c == '\0')
            flush();
        else
            arg += c;
    }
    if (!arg.empty()) flush();
    return line;
}

}  // namespace nebula
