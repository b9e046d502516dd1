#pragma once
// SIGINT and SIGTERM (Ctrl-C, `kill`, a batch system's time limit) during gen, prep or render:
// the process stops at once, removes the temporaries it was writing (data/TemporaryFiles.h),
// says so in one line and exits 130 (SIGINT) or 143 (SIGTERM), as a shell reports a signal.
// Every output already renamed into place is complete and stays; nothing half-written does.
//
// The handler does its work itself (unlink, write, _exit: all async-signal-safe) instead of
// setting a flag for the long loops to poll: the loops are in libraries (HDF5, GL, OpenEXR)
// that would not poll it, and stopping "within a second" must hold inside them too.

namespace nebula {

// Installs the handlers for this process. Call once, first thing in main.
void installInterruptHandlers();

}  // namespace nebula
