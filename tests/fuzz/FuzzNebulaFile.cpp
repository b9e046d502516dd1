// The nebula-file (HDF5) reader: a file that declares more than it holds, or holds nonsense, is
// an error value. HDF5 needs a file, so the input goes to a temporary one.
#include "FuzzTarget.h"
#include "data/NebulaFile.h"

NEBULA_FUZZ_TARGET(nebula_file)
{
    const nebula::fuzz::InputFile file("nebula_file", data, size, ".h5");
    if (!nebula::looksLikeHdf5(file.path)) return 0;
    // Info first (attributes and levels only), then everything, as `nebula info` and render do.
    if (nebula::readNebulaFileInfo(file.path).ok()) (void)nebula::readNebulaFile(file.path);
    return 0;
}
