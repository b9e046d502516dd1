#pragma once
// Internal to src/data (includes hdf5.h, which only this library's sources see): an owning
// HDF5 identifier, and the switch that keeps HDF5's own error stack off stderr.

#include <hdf5.h>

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
    Hdf5Handle(Hdf5Handle&& other) noexcept : _id(other._id), _close(other._close) { other._id = -1; }
    Hdf5Handle& operator=(Hdf5Handle&&) = delete;
    hid_t get() const { return _id; }
    bool valid() const { return _id >= 0; }

private:
    hid_t _id;
    herr_t (*_close)(hid_t);
};

// HDF5 prints its error stack to stderr by default; we report our own one-line messages.
inline void silenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

}  // namespace nebula
