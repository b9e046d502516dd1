#pragma once
// Every reader of a user-named input (nebula files, raw and HDF5 imports, catalogues, scene
// files, images, tables) asks here first. Opening a FIFO for reading blocks until a writer
// appears (forever, for a hostile input), and a device or socket is never a file we can parse,
// so the type is checked with stat() BEFORE anything opens the path.

#include <string>

namespace nebula {

// Empty when `path` names (through symbolic links) a regular file; otherwise a message naming
// the path: "x.h5: cannot open: is a FIFO (named pipe), not a regular file", "x.h5: cannot
// open (No such file or directory)".
std::string regularFileProblem(const std::string& path);

// Only the type half of that: empty for a regular file and for a path stat() cannot see (the
// caller's own open reports those in its words); otherwise "is a FIFO (named pipe), not a
// regular file".
std::string nonRegularFileProblem(const std::string& path);

}  // namespace nebula
