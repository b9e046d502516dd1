#include "data/HiiRegionFile.h"

namespace nebula {

void writeHiiRegionFile(const std::string& path, const HiiRegionGenerator& generator,
                        const std::vector<double>& timesMyr, NebulaFileMetadata metadata,
                        const std::function<void(int step, const HiiStepReport&)>& onStep)
{
    metadata.timesMyr = timesMyr;
    const int steps = int(timesMyr.size());
    NebulaFileWriter writer(path, metadata, steps);
    for (int i = 0; i < steps; ++i) {
        HiiStepReport report;
        writer.writeTimeStep(i, generator.generate(timesMyr[size_t(i)], &report));
        if (onStep) onStep(i, report);
    }
    writer.commit();
}

}  // namespace nebula
