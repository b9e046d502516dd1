#include "scene/SceneFileWatch.h"

#include <fstream>
#include <system_error>

namespace nebula {

namespace {

// At most one byte more than a scene file may have (SceneLoader refuses it then, with its
// message): a hostile file is not read whole to be compared.
constexpr std::streamsize kMaxTextBytes = (16 << 20) + 1;

std::optional<std::string> readCapped(const std::string& path)
{
    // Never opened unless a regular file: opening a FIFO blocks until a writer comes.
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::string text(size_t(kMaxTextBytes), '\0');
    in.read(text.data(), kMaxTextBytes);
    text.resize(size_t(in.gcount()));
    return text;
}

}  // namespace

SceneFileWatch::SceneFileWatch(std::string path, std::string knownText, Clock::duration interval)
    : _path(std::move(path)), _known(std::move(knownText)), _interval(interval), _seen(stamp())
{
}

std::optional<SceneFileWatch::Stamp> SceneFileWatch::stamp() const
{
    std::error_code error;
    Stamp s;
    s.time = std::filesystem::last_write_time(_path, error);
    if (error) return std::nullopt;
    s.size = std::filesystem::file_size(_path, error);
    if (error) return std::nullopt;
    return s;
}

std::optional<std::string> SceneFileWatch::poll(Clock::time_point now)
{
    if (now - _lastCheck < _interval) return std::nullopt;
    _lastCheck = now;
    const std::optional<Stamp> current = stamp();
    if (!current || current == _seen) {
        _pending.reset();
        return std::nullopt;
    }
    if (current != _pending) {  // seen changing: read it when it has held for an interval
        _pending = current;
        return std::nullopt;
    }
    _pending.reset();
    _seen = current;
    std::optional<std::string> text = readCapped(_path);
    if (!text || *text == _known) return std::nullopt;  // gone again; touched, saved unchanged
    _known = std::move(*text);
    return _known;
}

std::string SceneFileWatch::take()
{
    _seen = stamp();
    _pending.reset();
    // Whatever is there: the loader says what is wrong with a special file or a missing one.
    const std::string text = readCapped(_path).value_or("");
    _known = text;
    return text;
}

}  // namespace nebula
