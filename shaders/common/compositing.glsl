// Front-to-back emission-absorption along one segment (thesis eqs. 2.1-2.3), per band.
// Mirror of RadianceAccumulator::addSegment in src/physics/compositing.cpp:
//   C += T * j * L * f(sigma L),  f(x) = (1 - e^-x) / x;   T *= e^(-sigma L)

// f(x) from the segment's own attenuation e^-x, so each segment costs one exp per band; the
// series below x = 1e-2 avoids float cancellation in 1 - e^-x (its error < x^4/120).
vec3 segmentEscapeFraction(vec3 x, vec3 attenuation)
{
    vec3 series = 1.0 - x * (0.5 - x * (1.0 / 6.0 - x * (1.0 / 24.0)));
    vec3 direct = (1.0 - attenuation) / max(x, vec3(1e-30));
    return mix(direct, series, lessThan(x, vec3(1e-2)));
}

void addSegment(inout vec3 radiance, inout vec3 transmittance, vec3 source, vec3 sigma,
                float len)
{
    vec3 x = sigma * len;
    vec3 attenuation = exp2(x * -1.44269504);  // e^-x; exp2 measured a few % faster on llvmpipe
    radiance += transmittance * source * (len * segmentEscapeFraction(x, attenuation));
    transmittance *= attenuation;
}

// kEarlyTerminationTransmittance in src/physics/compositing.h.
const float kEarlyTerminationTransmittance = NEBULA_EARLY_TERMINATION_TRANSMITTANCE;
