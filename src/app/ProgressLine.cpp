#include "app/ProgressLine.h"

#include <unistd.h>

#include <cstdio>

namespace nebula {

ProgressLine::ProgressLine(std::string label, int total, bool quiet, std::string unit)
    : _label(std::move(label)),
      _unit(std::move(unit)),
      _total(total),
      _quiet(quiet),
      _terminal(::isatty(STDERR_FILENO) == 1),
      _start(std::chrono::steady_clock::now())
{
}

void ProgressLine::update(int done, const std::string& detail)
{
    if (_quiet) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - _start).count();
    const double eta = done > 0 ? elapsed / done * (_total - done) : 0.0;
    char rate[64] = "";
    if (!_unit.empty() && elapsed > 0.0)
        std::snprintf(rate, sizeof rate, ", %.3g %s/s", done / elapsed, _unit.c_str());
    std::fprintf(stderr, "%s[%s] %d/%d (%3.0f%%) %.1f s elapsed%s, ETA %.1f s%s%s%s",
                 _terminal ? "\r\033[K" : "", _label.c_str(), done, _total,
                 100.0 * done / (_total > 0 ? _total : 1), elapsed, rate, eta,
                 detail.empty() ? "" : "  ", detail.c_str(), _terminal ? "" : "\n");
    std::fflush(stderr);
}

void ProgressLine::finish(const std::string& summary)
{
    if (_quiet) return;
    std::fprintf(stderr, "%s[%s] %s\n", _terminal ? "\r\033[K" : "", _label.c_str(),
                 summary.c_str());
}

}  // namespace nebula
