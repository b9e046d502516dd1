#pragma once
// A catalogue nebula's volume fitted to its photograph, end to end: the one pipeline behind
// `nebula reconstruct` and a scene's [nebula.photograph] (scene/PhotographCache.h).
//
//   1. the photograph: the one named, or the nebula's own (data/NebulaPhotographs.h photographsOf:
//      by name, else by sky position), read and mapped sky <-> pixel;
//   2. the catalogue's stars brighter than magLimit masked and inpainted (data/PhotoStarRemoval.h);
//   3. the cube: sizePc when given, else sizeFactor times the catalogue's major axis, at most
//      0.95 of the photograph's field (so its face is covered); its field as the Sun sees it
//      (data/PhotoField.h), refused when less than half of it lies inside the photograph;
//   4. the fit (data/PhotoReconstruction.h) with the nebula's own optics and stars. A nebula
//      given no star, of a type that has one (scene/CatalogMorphology.h), gets the invented star
//      `nebula reconstruct` writes: 20000 K, invisible, where the type puts it, at 1, 10 and 100
//      times the type's default luminosity, keeping the best fit (its light on the dust is a free
//      parameter of the look: without the brighter tries reflection nebulae cannot scatter
//      enough, M78's flux came out 0.1).
//
// No GL: the fit renders with the CPU mirror of the ray caster.

#include <functional>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "data/NebulaCatalog.h"
#include "data/NebulaPhotographs.h"
#include "data/NebulaVolume.h"
#include "data/PhotoField.h"
#include "data/PhotoReconstruction.h"
#include "scene/Scene.h"

namespace nebula {

struct PhotoNebulaInputs {
    CatalogNebula nebula;         // where, how far, what type
    std::string photographsPath;  // Stellarium's textures.json
    std::string image;            // a photograph by file name; "" = the nebula's own
    std::string starsPath;        // catalogue of the stars removed first; "" = none removed
    double magLimit = 11.0;
    double maxStarRadiusPx = 24.0;
    int resolution = 64;
    int iterations = 6;
    double sizePc = 0.0;  // > 0: the cube's edge; else sizeFactor * the major axis
    double sizeFactor = 1.5;
    double brightness = 0.0;              // stops on the photograph's decoded values
    DepthModel depth = DepthModel::Auto;  // data/PhotoReconstruction.h
    double edgeFade = 0.1;                // data/PhotoField.h
    bool roundFade = false;
    // The optics it is fitted with (dust, emission, band exposure) and its [[nebula.star]]s
    // (offsets in pc); an empty star list: the invented star above, or none.
    NebulaSettings settings;
    std::function<void(const std::string&)> log;  // progress lines; may be empty
};

struct PhotoNebulaFit {
    NebulaVolume volume;
    ReconstructionReport report;
    Photograph photograph;  // the one fitted, with its credit
    std::string imagePath;
    double sizePc = 0.0;
    glm::dvec3 rotationDeg{0.0};            // facing the Sun, north up (scene/NebulaPlacement.h)
    glm::dvec3 north{0.0};                  // celestial north at the nebula, ICRS
    double fieldDeg = 0.0;                  // the cube's angular size from the Sun
    std::vector<NebulaStarSettings> stars;  // what it was lit with (given, or the chosen one)
    PhotoField field;                       // the target, star-free, as the Sun sees the cube
    int starsRemoved = 0;

    // "IMAGE (Stellarium's deep-sky photographs; credit: ...; licence: ...)": the source of
    // every file made from it.
    std::string provenance() const;
};

// The photograph the fit uses: inputs.image when given, else the nebula's own (by name, else by
// sky position; data/NebulaPhotographs.h photographsOf). `log` (may be empty) says which.
// Throws InputError when there is none.
const Photograph& choosePhotograph(const PhotoNebulaInputs& inputs, const NebulaPhotographs& set,
                                   const std::function<void(const std::string&)>& log = {});

// The invented star of `nebula`'s type for a cube sizePc across, at `luminosityLsun`: 20000 K,
// not drawn as a sprite (no catalogue has it), where the type puts it; none for a type without
// one (dark nebulae, supernova remnants).
std::vector<NebulaStarSettings> inventedPhotoStar(const CatalogNebula& nebula, double sizePc,
                                                  double luminosityLsun);

// Throws InputError for what the user can fix (no photograph, a photograph that misses the
// nebula, unreadable files, no usable size) and std::runtime_error for internal failures.
PhotoNebulaFit reconstructFromPhotograph(const PhotoNebulaInputs& inputs);

}  // namespace nebula
