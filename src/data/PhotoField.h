#pragma once
// What a photograph shows of one nebula's cube, as the Sun sees it: the N x N target image the
// reconstruction fits (data/PhotoReconstruction.h), in linear radiance.
//
// Geometry. The cube (edge sizePc at distancePc) is placed facing the Sun (scene/NebulaPlacement.h
// rotationFacingTheSun): north up, west to the right. Pixel (i, j), row 0 at the top, looks along
// the direction d0 + xi (-east) + eta north, xi = ((i + 1/2) / N - 1/2) w, eta = (1/2 - (j + 1/2)
// / N) w, w = sizePc / distancePc: the cube's mid-plane seen from the Sun, as the render's camera
// at the Sun frames it (the reconstruction fits orthographically and warps its volume for this
// perspective: data/PerspectiveWarp.h). Each
// pixel averages supersample^2 points of the photograph (bilinear between its pixels): an area
// average, since a cube pixel covers many photograph pixels.
//
// Values. A photograph's pixels are sRGB-encoded and stretched by its maker (non-linear curves,
// clipped cores). We cannot undo a stretch we do not know, so we match in the photograph's own
// decoded space: radiance = sRGB^-1(value) * 2^brightness, which the render, with the linear
// tone curve at exposure 0, encodes back to the same value. What is matched is the look, not
// physical surface brightness; the photograph's tone curve becomes part of the nebula's
// emissivity (said in every file's provenance).
//
// The sky background (a photograph's dark level is never 0) is taken as the 5th percentile of
// the field per band and subtracted, so that the cube's faces are empty, and the outer
// edgeFade of the face fades to 0 (a smoothstep), so a nebula cut off by the frame does not
// end in a hard edge (with roundFade, toward the inscribed circle: nor in a square).

#include <glm/vec3.hpp>
#include <vector>

#include "data/NebulaPhotographs.h"
#include "data/PngImage.h"

namespace nebula {

struct PhotoFieldOptions {
    int size = 64;            // N, pixels per cube edge
    int supersample = 4;      // points per pixel edge
    double brightness = 0.0;  // stops on the decoded values
    double edgeFade = 0.1;    // fraction of the face edge faded to 0 on each side
    // Fade to 0 at the circle inscribed in the face (its corners dropped) instead of at the
    // face's edges: among other nebulae in 3D, a square face shows as a square.
    bool roundFade = false;
    bool subtractBackground = true;
};

struct PhotoField {
    int size = 0;
    std::vector<glm::dvec3> radiance;  // size^2, row 0 at the top
    glm::dvec3 background{0.0};        // what was subtracted, linear
    double coverage = 0.0;             // fraction of the sample points inside the photograph
};

// Throws std::invalid_argument for an empty image, a mapping built for another size, or
// non-positive sizes.
PhotoField photoField(const RgbImage& photo, const PhotographMapping& mapping, double raDeg,
                      double decDeg, double sizePc, double distancePc,
                      const PhotoFieldOptions& options = {});

}  // namespace nebula
