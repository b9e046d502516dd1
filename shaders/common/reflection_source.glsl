// Source and extinction of the reflection/emission model at one point (thesis eqs. 2.6-2.9;
// src/physics/reflection_optics.h, which states every formula; the CPU mirror is
// src/physics/reflection_integrator.cpp). Samplers come in as arguments so that the main pass
// and the multiple-scattering difference pass can evaluate different resolution levels.
// The volume texture holds rho, e_Ha, e_O3 and the first star's V-band optical depth tau_0;
// a second texture the other stars' tau_1..3 (star_transmittance.h): one or two fetches a
// sample, which is what a software rasteriser's time goes into (twice that between two time
// steps, common/time_blend.glsl).
#include "common/time_blend.glsl"

uniform sampler2D u_bandTable;      // Q_b(tau_cell,V, theta), RGB = bands R, V, B
uniform float u_tauBins;            // rows of the table
uniform float u_tauMin;             // tau of row 0 (log spacing, the default: > 0)
uniform float u_tauSpan;            // log(tauMax / tauMin) or tauMax - tauMin
uniform float u_densityScale;       // V-band scattering depth of one cube edge at density 1
uniform float u_viewOpacity;        // [render] opacity: the view ray's dust only (reflection_optics.h)
uniform vec3 u_relativeExtinction;  // A_b / A_V
uniform float u_inverseAlbedo;      // tau_opt = tau_sct / a
uniform vec3 u_haEmission;          // strength * colour of H-alpha
uniform vec3 u_o3Emission;          // strength * colour of [OIII]
uniform float u_sizePc;             // cube edge in parsecs: r in pc for the inverse-square law
// NEBULA_STAR_COUNT (0..4, defined by the program, ReflectionNebulaDrawable.cpp): the number of
// illuminating stars, a compile-time constant because llvmpipe runs the code of a uniform branch
// it cannot prove dead (measured: four guarded star terms cost twice one).
#ifndef NEBULA_STAR_COUNT
#define NEBULA_STAR_COUNT NEBULA_MAX_ILLUMINATING_STARS
#endif
// The star terms below are written out for four stars (the channels of two textures).
#if NEBULA_MAX_ILLUMINATING_STARS != 4
#error "reflection_source.glsl handles exactly four illuminating stars"
#endif
uniform vec3 u_starTex[NEBULA_MAX_ILLUMINATING_STARS];         // their positions in texture space
uniform vec3 u_starLuminosity[NEBULA_MAX_ILLUMINATING_STARS];  // their luminosity per band, L_sun

const float kPi = 3.14159265358979;

#ifdef NEBULA_DIFFUSE_LIGHT
// Multiple scattering (physics/diffuse_light.h diffuseInScattering): on the solve's coarse grid
// over the same unit cube, the scattered light's fluence per band with k2 = <P_2> along its
// flow, and the mean flow f; the source toward the eye is
//   sigma_s phi [p_HG(mu; g |f|) + 5 / (4 pi) g^2 (k2 - |f|^2) P_2(mu)], mu = toEye . f^.
uniform sampler3D u_diffuseFluence;  // phi_R, phi_V, phi_B, k2
uniform sampler3D u_diffuseFlow;     // f
uniform vec3 u_phaseG;               // HG g per band

vec3 diffuseInScattering(vec3 p, vec3 toEye, vec3 sigmaSct)
{
    vec4 lobe = texture(u_diffuseFluence, p);
    vec3 flow = texture(u_diffuseFlow, p).rgb;
    float a = min(length(flow), 1.0);
    float mu = a > 0.0 ? clamp(dot(flow, toEye) / length(flow), -1.0, 1.0) : 0.0;
    vec3 g = u_phaseG * a;
    vec3 d = max(1.0 + g * g - 2.0 * g * mu, vec3(1e-12));
    vec3 phase = (0.25 / kPi) * (1.0 - g * g) / (d * sqrt(d)) +
                 (1.25 / kPi) * u_phaseG * u_phaseG * (lobe.a - a * a) * (1.5 * mu * mu - 0.5);
    return sigmaSct * max(lobe.rgb, vec3(0.0)) * max(phase, vec3(0.0));
}
#endif

// Mirror of ScatteringTable::tauTexCoord: row centres at (i + 0.5) / n, clamped to the ends.
// The spacing is a branch on a uniform that llvmpipe would evaluate both ways, so the log form
// (every table the renderer makes) is written branch-free and the linear one only when asked.
float tauTexCoord(float tau)
{
#ifdef NEBULA_LINEAR_TAU_ROWS
    float f = (tau - u_tauMin) / u_tauSpan;
#else
    float f = log2(max(tau / u_tauMin, 1e-30)) * (0.69314718 / u_tauSpan);  // one log2 a sample
#endif
    return (clamp(f, 0.0, 1.0) * (u_tauBins - 1.0) + 0.5) / u_tauBins;
}

// Light of one star scattered toward the eye per unit length: L_ill * Q * sigma_sct, with
// tauV the optical depth from the star at p.
vec3 scatteredStarLight(float tauV, vec3 starTex, vec3 luminosity, vec3 p, vec3 toEye,
                        float tauRow, vec3 sigmaSct, float rMinPc)
{
    vec3 fromStar = p - starTex;
    float rTex = length(fromStar);
    float rPc = max(rTex * u_sizePc, rMinPc);
    vec3 transmitted = exp2(tauV * (-1.44269504 * u_relativeExtinction));
    vec3 illumination = luminosity * transmitted * ((0.25 / kPi) / (rPc * rPc));
    // At the star itself the direction is undefined; 0 as in the CPU mirror.
    float cosTheta = rTex > 0.0 ? dot(fromStar, toEye) / rTex : 0.0;
    // Columns are uniform in sin(theta / 2) (reflection_optics.h: BandScatteringTable).
    float thetaCoord = sqrt(max(0.5 - 0.5 * cosTheta, 0.0));
    vec3 q = texture(u_bandTable, vec2(thetaCoord, tauRow)).rgb;
    return illumination * q * sigmaSct;
}

// source j_b and extinction sigma_opt,b at p for a level with voxel size `cell`.
void reflectionSample(sampler3D volume, sampler3D starDepths, float cell, float rMinPc, vec3 p,
                      vec3 toEye, out vec3 source, out vec3 sigma)
{
    vec4 s = volumeAt(volume, p);  // rho, e_Ha, e_O3, tau_0
    float rho = max(s.r, 0.0);
    source = u_haEmission * max(s.g, 0.0) + u_o3Emission * max(s.b, 0.0);
    vec3 sigmaSct = (u_viewOpacity * u_densityScale * rho) * u_relativeExtinction;
    sigma = sigmaSct * u_inverseAlbedo;
    // Dust-free gas scatters nothing: skip the star terms (most of a generated cube).
    if (rho <= 0.0) return;
    float tauRow = tauTexCoord(u_densityScale * rho * cell);
#ifdef NEBULA_DIFFUSE_LIGHT
    source += diffuseInScattering(p, toEye, sigmaSct);
#endif
#if NEBULA_STAR_COUNT > 0
    source += scatteredStarLight(s.a, u_starTex[0], u_starLuminosity[0], p, toEye, tauRow,
                                 sigmaSct, rMinPc);
#endif
#if NEBULA_STAR_COUNT > 1
    vec3 t = starDepthsAt(starDepths, p).rgb;  // tau_1, tau_2, tau_3
    source += scatteredStarLight(t.r, u_starTex[1], u_starLuminosity[1], p, toEye, tauRow,
                                 sigmaSct, rMinPc);
#endif
#if NEBULA_STAR_COUNT > 2
    source += scatteredStarLight(t.g, u_starTex[2], u_starLuminosity[2], p, toEye, tauRow,
                                 sigmaSct, rMinPc);
#endif
#if NEBULA_STAR_COUNT > 3
    source += scatteredStarLight(t.b, u_starTex[3], u_starLuminosity[3], p, toEye, tauRow,
                                 sigmaSct, rMinPc);
#endif
}
