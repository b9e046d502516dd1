#pragma once
// An HII region (HiiRegionGenerator.h) written as a nebula file of its time steps: what
// `nebula gen --time-steps` writes and what a scene's [nebula.hii_region] is cached as.

#include <functional>
#include <string>
#include <vector>

#include "data/HiiRegionGenerator.h"
#include "data/NebulaFile.h"

namespace nebula {

// Every parameter as key=value words, to the last bit of each number: the provenance written
// into the file and what a cached file is named after.
std::string hiiRegionDescription(const HiiRegionParams& params, int timeSteps, double startMyr,
                                 double timeSpanMyr);

// Generates the step at each of `timesMyr` (metadata.timesMyr is set to them) and writes them
// to `path` atomically (NebulaFileWriter: nothing is left under `path` on failure). onStep, when
// given, is told each step as it is written; beforeWrite, when given, may add to each step's
// volume before it is written (stored star light). Throws std::invalid_argument for bad
// parameters, std::runtime_error naming the file when it cannot be written. Returns the levels
// per step.
size_t writeHiiRegionFile(const std::string& path, const HiiRegionGenerator& generator,
                          const std::vector<double>& timesMyr, NebulaFileMetadata metadata,
                          const std::function<void(int step, const HiiStepReport&)>& onStep = {},
                          const std::function<void(int step, NebulaVolume&)>& beforeWrite = {});

}  // namespace nebula
