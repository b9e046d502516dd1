#pragma once
// Whether the HDF5 library may be entered from several threads at once. Our readers run on
// prefetchers, playback and residency threads; a libhdf5 built without --enable-threadsafe keeps
// unguarded global state (identifier tables, the error stack, caches), so then every HDF5 call
// of src/data goes through one process-wide mutex (Hdf5Lock in Hdf5Handle.h). Checked once.

namespace nebula {

// H5is_library_threadsafe(), asked once per process.
bool hdf5LibraryIsThreadSafe();
// True when our HDF5 calls are serialised through the process-wide mutex (the library is not
// thread-safe).
bool hdf5CallsSerialised();

}  // namespace nebula
