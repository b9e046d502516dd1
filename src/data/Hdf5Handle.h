#pragma once
// Internal to src/data (includes hdf5.h, which only this library's sources see): an owning
// HDF5 identifier, the switch that keeps HDF5's own error stack off stderr, and the lock that
// serialises HDF5 calls when the library is not thread-safe (Hdf5Library.h).

#include <hdf5.h>

#include <mutex>

namespace nebula {

// Owns one HDF5 identifier and closes it with the matching function.
class Hdf5Handle {
public:
    Hdf5Handle(hid_t id, herr_t (*close)(hid_t)) : _id(id), _close(close) {}
    ~Hdf5Handle()
    {
        if (_id >= 0) _close(_id);
    }
    Hdf5Handle(const Hdf5Handle&) = delete;
    Hdf5Handle& operator=(const Hdf5Handle&) = delete;
    // Movable, so a function can open and return one.
    Hdf5Handle(Hdf5Handle&& other) noexcept : _id(other._id), _close(other._close)
    {
        other._id = -1;
    }
    Hdf5Handle& operator=(Hdf5Handle&&) = delete;
    hid_t get() const { return _id; }
    bool valid() const { return _id >= 0; }

private:
    hid_t _id;
    herr_t (*_close)(hid_t);
};

// The process-wide mutex every HDF5 call of ours holds when the library is not thread-safe;
// nullptr when it is (then the calls run concurrently, as HDF5's own lock allows).
std::recursive_mutex* hdf5SerialisingMutex();

// Held for the whole of each public entry point that calls HDF5 (declared before any
// Hdf5Handle, so handles close under it). Recursive: one entry point may call another.
class Hdf5Lock {
public:
    Hdf5Lock() : _mutex(hdf5SerialisingMutex())
    {
        if (_mutex) _mutex->lock();
    }
    ~Hdf5Lock()
    {
        if (_mutex) _mutex->unlock();
    }
    Hdf5Lock(const Hdf5Lock&) = delete;
    Hdf5Lock& operator=(const Hdf5Lock&) = delete;

private:
    std::recursive_mutex* _mutex;
};

// HDF5 prints its error stack to stderr by default; we report our own one-line messages.
inline void silenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

}  // namespace nebula
