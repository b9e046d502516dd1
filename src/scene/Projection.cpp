#include "scene/Projection.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace nebula {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// The dome's frame in the eye frame (Projection.h): zenith, the image's up at the centre (the
// back of the dome), the image's right.
struct DomeFrame {
    glm::dvec3 zenith, up, right;
};

DomeFrame domeFrame(double tiltDeg)
{
    const double t = tiltDeg * kDeg;
    const glm::dvec3 forward(0.0, 0.0, -1.0), up(0.0, 1.0, 0.0);
    return {std::cos(t) * forward + std::sin(t) * up, std::cos(t) * up - std::sin(t) * forward,
            glm::dvec3(1.0, 0.0, 0.0)};
}

double domeRadiusPx(int width, int height) { return 0.5 * std::min(width, height); }

}  // namespace

ProjectionKind projectionKindOf(const std::string& projection)
{
    if (projection == "fisheye") return ProjectionKind::Fisheye;
    if (projection == "equirectangular") return ProjectionKind::Equirectangular;
    return ProjectionKind::Planar;
}

ImmersiveProjection immersiveProjectionOf(const CameraSettings& camera)
{
    ImmersiveProjection p;
    p.kind = projectionKindOf(camera.projection);
    p.fisheyeFovDeg = camera.fisheyeFovDeg;
    p.tiltDeg = camera.tiltDeg;
    return p;
}

std::optional<glm::dvec3> eyeDirectionOfPixel(const ImmersiveProjection& p, glm::dvec2 pixel,
                                              int width, int height)
{
    if (p.kind == ProjectionKind::Fisheye) {
        const double radius = domeRadiusPx(width, height);
        // s: y up, 1 at the circle.
        const glm::dvec2 s((pixel.x - 0.5 * width) / radius, (0.5 * height - pixel.y) / radius);
        const double rho = glm::length(s);
        if (rho > 1.0) return std::nullopt;
        const double theta = rho * 0.5 * p.fisheyeFovDeg * kDeg;
        const DomeFrame f = domeFrame(p.tiltDeg);
        if (rho == 0.0) return f.zenith;
        return std::cos(theta) * f.zenith + std::sin(theta) / rho * (s.x * f.right + s.y * f.up);
    }
    if (p.kind == ProjectionKind::Equirectangular) {
        const double lon = (pixel.x / width - 0.5) * 2.0 * kPi;
        const double lat = (0.5 - pixel.y / height) * kPi;
        return glm::dvec3(std::cos(lat) * std::sin(lon), std::sin(lat),
                          -std::cos(lat) * std::cos(lon));
    }
    return std::nullopt;
}

std::optional<glm::dvec2> pixelOfEyeDirection(const ImmersiveProjection& p, const glm::dvec3& dir,
                                              int width, int height)
{
    const double length = glm::length(dir);
    if (!(length > 0.0)) return std::nullopt;
    const glm::dvec3 d = dir / length;
    if (p.kind == ProjectionKind::Fisheye) {
        const DomeFrame f = domeFrame(p.tiltDeg);
        const double a = glm::dot(d, f.right), b = glm::dot(d, f.up), c = glm::dot(d, f.zenith);
        const double sinTheta = std::hypot(a, b);
        const double theta = std::atan2(sinTheta, c);
        const double halfFov = 0.5 * p.fisheyeFovDeg * kDeg;
        if (theta > halfFov) return std::nullopt;
        const double rho = theta / halfFov;
        const double radius = domeRadiusPx(width, height);
        glm::dvec2 s(0.0);
        if (sinTheta > 0.0) s = rho * glm::dvec2(a, b) / sinTheta;
        return glm::dvec2(0.5 * width + s.x * radius, 0.5 * height - s.y * radius);
    }
    if (p.kind == ProjectionKind::Equirectangular) {
        const double lon = std::atan2(d.x, -d.z);
        const double lat = std::asin(std::clamp(d.y, -1.0, 1.0));
        return glm::dvec2((lon / (2.0 * kPi) + 0.5) * width, (0.5 - lat / kPi) * height);
    }
    return std::nullopt;
}

glm::dvec3 eyeRayOriginOfPixel(const ImmersiveProjection& p, glm::dvec2 pixel, int width)
{
    if (p.kind != ProjectionKind::Equirectangular || p.odsEyeOffsetPc == 0.0)
        return glm::dvec3(0.0);
    const double lon = (pixel.x / width - 0.5) * 2.0 * kPi;
    return p.odsEyeOffsetPc * glm::dvec3(std::cos(lon), 0.0, std::sin(lon));
}

std::optional<glm::dvec2> pixelOfEyePoint(const ImmersiveProjection& p, const glm::dvec3& point,
                                          int width, int height)
{
    if (p.kind != ProjectionKind::Equirectangular || p.odsEyeOffsetPc == 0.0)
        return pixelOfEyeDirection(p, point, width, height);
    // The column whose origin r right(lon) has the point on its ray: the horizontal part of the
    // point has the component r along right(lon), i.e. rho sin(lonPoint - lon) = r.
    const double r = p.odsEyeOffsetPc;
    const double rho = std::hypot(point.x, point.z);
    if (!(rho > std::abs(r))) return std::nullopt;
    double lon = std::atan2(point.x, -point.z) - std::asin(r / rho);
    if (lon < -kPi) lon += 2.0 * kPi;
    if (lon >= kPi) lon -= 2.0 * kPi;
    const double lat = std::atan2(point.y, std::sqrt(rho * rho - r * r));
    return glm::dvec2((lon / (2.0 * kPi) + 0.5) * width, (0.5 - lat / kPi) * height);
}

glm::dvec2 pixelsPerRadian(const ImmersiveProjection& p, const glm::dvec3& dir, int width,
                           int height)
{
    const glm::dvec3 d = glm::normalize(dir);
    if (p.kind == ProjectionKind::Fisheye) {
        const DomeFrame f = domeFrame(p.tiltDeg);
        const double theta = std::acos(std::clamp(glm::dot(d, f.zenith), -1.0, 1.0));
        const double radial = domeRadiusPx(width, height) / (0.5 * p.fisheyeFovDeg * kDeg);
        const double stretch = theta > 1e-6 ? theta / std::sin(theta) : 1.0;
        return {radial, radial * stretch};
    }
    if (p.kind == ProjectionKind::Equirectangular) {
        const double cosLat = std::max(1e-9, std::sqrt(std::max(0.0, 1.0 - d.y * d.y)));
        return {width / (2.0 * kPi) / cosLat, height / kPi};
    }
    return {0.0, 0.0};
}

std::optional<WindowRect> windowBoundsOfSphere(const ImmersiveProjection& p,
                                               const glm::dvec3& centre, double radius, int width,
                                               int height)
{
    const WindowRect all{0.0, 0.0, double(width), double(height)};
    radius += std::abs(p.odsEyeOffsetPc);  // a ray from within r of the camera: within r more
    const double distance = glm::length(centre);
    if (!(distance > radius * 1.000001)) return all;
    const double alpha = std::asin(radius / distance);  // the cone's half-angle
    const glm::dvec3 c = centre / distance;
    constexpr double kPad = 2.0;
    auto padded = [&](double x0, double y0, double x1, double y1) {
        return WindowRect{std::max(0.0, x0 - kPad), std::max(0.0, y0 - kPad),
                          std::min(double(width), x1 + kPad), std::min(double(height), y1 + kPad)};
    };
    if (p.kind == ProjectionKind::Fisheye) {
        // In polar coordinates about the dome's zenith the cap lies within theta_c +- alpha and,
        // when it holds neither pole, azimuth phi_c +- beta, sin beta = sin alpha / sin theta_c.
        const DomeFrame f = domeFrame(p.tiltDeg);
        const double a = glm::dot(c, f.right), b = glm::dot(c, f.up);
        const double thetaC = std::atan2(std::hypot(a, b), glm::dot(c, f.zenith));
        const double halfFov = 0.5 * p.fisheyeFovDeg * kDeg;
        if (thetaC - alpha > halfFov) return std::nullopt;
        const double k = domeRadiusPx(width, height) / halfFov;
        const double rhoMin = std::max(0.0, thetaC - alpha) * k;
        const double rhoMax = std::min(halfFov, thetaC + alpha) * k;
        const double cx = 0.5 * width, cy = 0.5 * height;
        if (thetaC <= alpha || thetaC + alpha >= kPi)
            return padded(cx - rhoMax, cy - rhoMax, cx + rhoMax, cy + rhoMax);
        const double beta = std::asin(std::min(1.0, std::sin(alpha) / std::sin(thetaC)));
        const double phiC = std::atan2(b, a);
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        auto add = [&](double rho, double phi) {
            const double x = cx + rho * std::cos(phi), y = cy + rho * std::sin(phi);
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        };
        for (const double rho : {rhoMin, rhoMax})
            for (const double phi : {phiC - beta, phiC + beta}) add(rho, phi);
        // The sector's outer arc bulges furthest where it crosses an axis.
        for (int q = -4; q <= 4; ++q) {
            const double phi = q * 0.5 * kPi;
            if (phi > phiC - beta && phi < phiC + beta) add(rhoMax, phi);
        }
        return padded(x0, y0, x1, y1);
    }
    if (p.kind == ProjectionKind::Equirectangular) {
        const double lat = std::asin(std::clamp(c.y, -1.0, 1.0));
        const double lon = std::atan2(c.x, -c.z);
        const double y0 = (std::max(-0.5 * kPi, lat - alpha) / kPi + 0.5) * height;
        const double y1 = (std::min(0.5 * kPi, lat + alpha) / kPi + 0.5) * height;
        if (lat + alpha >= 0.5 * kPi || lat - alpha <= -0.5 * kPi)
            return padded(0.0, y0, double(width), y1);  // a pole inside: every longitude
        const double dLon = std::asin(std::min(1.0, std::sin(alpha) / std::cos(lat)));
        if (lon - dLon <= -kPi || lon + dLon >= kPi) return padded(0.0, y0, double(width), y1);
        return padded(((lon - dLon) / (2.0 * kPi) + 0.5) * width, y0,
                      ((lon + dLon) / (2.0 * kPi) + 0.5) * width, y1);
    }
    return all;
}

double pixelSolidAngle(const ImmersiveProjection& p, glm::dvec2 pixel, int width, int height)
{
    const std::optional<glm::dvec3> dir = eyeDirectionOfPixel(p, pixel, width, height);
    if (!dir) return 0.0;
    const glm::dvec2 scale = pixelsPerRadian(p, *dir, width, height);
    return 1.0 / (scale.x * scale.y);
}

}  // namespace nebula
