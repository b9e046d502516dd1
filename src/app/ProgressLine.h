#pragma once
// One progress line on stderr for long work: rewritten in place on a terminal, one line per
// update otherwise (logs, CI), never more often than needed.

#include <chrono>
#include <string>

namespace nebula {

class ProgressLine {
public:
    // With a unit ("frames"), each line also says how many of it are done per second.
    ProgressLine(std::string label, int total, bool quiet, std::string unit = "");
    void update(int done, const std::string& detail = "");
    void finish(const std::string& summary);

private:
    std::string _label;
    std::string _unit;
    int _total;
    bool _quiet;
    bool _terminal;
    std::chrono::steady_clock::time_point _start;
};

}  // namespace nebula
