#include "data/HiiRegionFile.h"

#include <iomanip>
#include <sstream>

namespace nebula {

std::string hiiRegionDescription(const HiiRegionParams& p, int timeSteps, double startMyr,
                                 double timeSpanMyr)
{
    std::ostringstream s;
    s << std::setprecision(17) << "seed=" << p.seed << " resolution=" << p.resolution
      << " size_pc=" << p.sizePc << " photon_rate_per_s=" << p.ionizingPhotonRate
      << " cloud_density_cm3=" << p.cloudDensity << " mach=" << p.mach
      << " spectral_slope=" << p.spectralSlope << " sound_speed_kms=" << p.soundSpeedKms
      << " shell_sound_speed_kms=" << p.shellSoundSpeedKms << " cloud_radius=" << p.cloudRadius
      << " oiii_fraction=" << p.oiiiFraction << " emission_strength=" << p.emissionStrength
      << " time_steps=" << timeSteps << " start_myr=" << startMyr
      << " time_span_myr=" << timeSpanMyr;
    return s.str();
}

size_t writeHiiRegionFile(const std::string& path, const HiiRegionGenerator& generator,
                          const std::vector<double>& timesMyr, NebulaFileMetadata metadata,
                          const std::function<void(int step, const HiiStepReport&)>& onStep,
                          const std::function<void(int step, NebulaVolume&)>& beforeWrite)
{
    metadata.timesMyr = timesMyr;
    const int steps = int(timesMyr.size());
    NebulaFileWriter writer(path, metadata, steps);
    size_t levels = 0;
    for (int i = 0; i < steps; ++i) {
        HiiStepReport report;
        NebulaVolume volume = generator.generate(timesMyr[size_t(i)], &report);
        if (beforeWrite) beforeWrite(i, volume);
        writer.writeTimeStep(i, volume);
        levels = volume.levels.size();
        if (onStep) onStep(i, report);
    }
    writer.commit();
    return levels;
}

}  // namespace nebula
