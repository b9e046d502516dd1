// Writes the binary seeds no text editor makes: a 16^3 nebula file (HDF5) and a 3x4 scattering
// table (EXR), with the project's own writers. Built with the fuzzers (tools/fuzz --seeds); the
// outputs are committed under tests/fuzz/corpus/, so this runs only when the formats change.
#include <cstdio>
#include <string>

#include "data/NebulaFile.h"
#include "data/NebulaGenerator.h"
#include "data/ScatteringTableFile.h"

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    nebula::GeneratorParams generator;
    generator.resolution = 16;
    generator.octaves = 2;
    nebula::writeNebulaFile(dir + "/nebula_file/gen16.h5", nebula::generateNebula(generator),
                            "fuzz", "seed for tests/fuzz");
    nebula::ScatteringTableParams table;
    table.tauBins = 3;
    table.thetaBins = 4;
    table.photonsPerTau = 256;
    table.seed = 1;
    nebula::writeScatteringTableExr(dir + "/scattering_exr/table-3x4.exr",
                                    nebula::buildScatteringTable(table));
    return 0;
}
