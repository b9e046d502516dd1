#pragma once
// The multi-resolution approximation of multiple scattering (thesis 2.5.5 and 3.4.2; Magnor et
// al. 2005), as a quality option of a reflection/emission nebula. docs/optics.md says exactly
// what is computed; in short, for levels k = 1 .. K of the nebula's mip pyramid (K <= 3, the
// coarsest 16^3):
//
//   D_k = I(level k, cells of level k) - I(level k, cells of level k - 1), ray cast at the same
//         sample points into an image of 1 / 2^k of the render size, with 1 / 2^k of the steps
//         (level k's own sampling);
//   final radiance = I(level 0) + sum_k bilinear up-sampling of D_k.
//
// A level's cells enter only through tau_cell = sigma_sct * cell, the band-table row: deeper
// cells hold more of their own multiple-scattering gain (reflection_optics.h, Q = P / S_1).
// Density per unit length is the same physical medium at every level (box averages), so
// emission, star light and extinction cancel in D_k: it is only the extra light scattered
// within cells of size 2^k voxels instead of 2^(k-1). The thesis's variant subtracts renders of
// two different levels, which also subtracts the coarser level's lost detail (a blur that is
// not multiple scattering); docs/optics.md compares both with the path tracer.
//
// Each D_k is drawn by a pre-render camera (relative to the main one, so it sees the same view)
// into a float texture; the nebula's main pass samples them. Cost per pass ~ 1/4^k of the
// pixels x 1/2^k of the steps x 2 table lookups: ~ 1/4 of the single-scattering pass in all.

#include <memory>
#include <vector>

#include <osg/Camera>
#include <osg/Texture2D>

#include "physics/reflection_optics.h"
#include "physics/star_transmittance.h"
#include "render/SceneGraphBuilder.h"

namespace nebula {

class ShaderLibrary;

// The passes of one nebula, kept (NebulaNode::multipleScattering) so that new star light or
// optics reach them as they reach its main drawable (IlluminationUpdater).
class MultipleScatteringLevels {
public:
    // The coarse levels the passes draw: level k of the pyramid for k = 1 .. levels().
    const VolumeLevel& level(int k) const { return _levels.at(size_t(k - 1)); }
    int levels() const { return int(_levels.size()); }
    // The star light swept through each of those levels (result[k - 1] for level k); any thread.
    std::vector<std::vector<StarTransmittanceField>> sweep(
        const ReflectionEmissionOptics& optics, const std::vector<IlluminatingStar>& stars) const;
    // Swaps in light swept by sweep() (same number of stars as before).
    void setIllumination(const std::vector<std::vector<StarTransmittanceField>>& perLevel,
                         VolumeTextureFormat format);
    // New levels of the same resolutions (another time step of the nebula, passLevels) and
    // the light swept through them.
    void setLevels(std::vector<VolumeLevel> levels,
                   const std::vector<std::vector<StarTransmittanceField>>& perLevel,
                   VolumeTextureFormat format);
    // Optics, table and stars, as ReflectionNebulaDrawable::setMedium.
    void setMedium(const ReflectionEmissionOptics& optics, const ScatteringTable& axes,
                   const BandScatteringTable& bandTable, double sizePc,
                   const std::vector<IlluminatingStar>& stars);

private:
    friend int attachMultipleScattering(BuiltScene&, const Scene&, int, int, VolumeTextureFormat,
                                        const ShaderLibrary&);
    std::vector<VolumeLevel> _levels;
    std::vector<osg::ref_ptr<NebulaDrawable>> _passes;  // the difference drawable of each level
};

// Adds the passes for every reflection/emission nebula whose scene settings ask for multiple
// scattering; renderWidth x renderHeight is the size the scene is drawn at. Pass cameras are
// added to built.root and each nebula's passes kept in its NebulaNode::multipleScattering.
// Returns the number of difference passes added.
int attachMultipleScattering(BuiltScene& built, const Scene& scene, int renderWidth,
                             int renderHeight, VolumeTextureFormat format,
                             const ShaderLibrary& shaders);

// Cells of the coarsest pass: half the cube edge (tested against the path tracer: the thesis's
// 16^3 leaves most of a dense nebula's multiple scattering out, docs/optics.md).
constexpr int kCoarsestMultipleScatteringResolution = 2;

// The levels multiple scattering uses for a finest resolution n: log2(n / 2), at most 6.
int multipleScatteringLevels(int finestResolution);

// Levels 1 .. `levels` of a volume whose own pyramid is `pyramid` (finest first): its levels
// where it has them, then halved on (the pyramid stops at 16^3, the passes go on to cells of a
// few per cube edge, where the light of a dense nebula as a whole scatters many times).
std::vector<VolumeLevel> passLevels(const std::vector<VolumeLevel>& pyramid, int levels);

// The star light swept through each level (result[i] for levels[i]), on `threads` (0: all).
std::vector<std::vector<StarTransmittanceField>> sweepLevels(
    const std::vector<VolumeLevel>& levels, const ReflectionEmissionOptics& optics,
    const std::vector<IlluminatingStar>& stars, int threads = 0);

}  // namespace nebula
