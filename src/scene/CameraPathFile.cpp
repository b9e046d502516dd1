#include "scene/CameraPathFile.h"

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>

#include "data/CatalogText.h"

namespace nebula {

namespace {

constexpr const char* kColumns[] = {
    "time_s", "eye_x_pc", "eye_y_pc", "eye_z_pc", "forward_x",      "forward_y",      "forward_z",
    "up_x",   "up_y",     "up_z",     "fov_deg",  "exposure_stops", "overlay_opacity"};
constexpr int kColumnCount = int(sizeof kColumns / sizeof kColumns[0]);
// exposure_stops and overlay_opacity are optional: files of other tools need not have them.
constexpr int kExposureColumn = 11;
constexpr int kOverlayColumn = 12;
constexpr const char* kHeader =
    "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg,"
    "exposure_stops,overlay_opacity";
// Vectors already unit and orthogonal to this are kept as written: re-normalising a unit vector
// can move its last bit, and an exported path must play back bitwise the same.
constexpr double kUnitTolerance = 1e-12;

}  // namespace

CameraPathReadResult readCameraPathFile(const std::string& path)
{
    CameraPathReadResult result;
    int columnAt[kColumnCount];
    CatalogLoadStats stats;
    std::string firstRowError;
    const CsvSchema schema{kColumns, kColumnCount, kExposureColumn, kHeader};
    const std::string fileError = readCsvCatalog(
        path, schema, columnAt, stats,
        [&](const std::vector<std::string>& fields, std::size_t line, std::string& reason) {
            double v[kColumnCount];
            // An empty (or absent) exposure_stops or overlay_opacity is "not given" (the scene's
            // value); every other field must be a number.
            const auto given = [&](int c) {
                return columnAt[c] >= 0 && !trim(fields[size_t(columnAt[c])]).empty();
            };
            const bool exposureGiven = given(kExposureColumn), overlayGiven = given(kOverlayColumn);
            for (int c = 0; c < kColumnCount; ++c)
                if ((c < kExposureColumn || given(c)) &&
                    !parseFiniteNumber(fields[size_t(columnAt[c])], v[c])) {
                    reason = std::string(kColumns[c]) + ": expected a finite number, got '" +
                             fields[size_t(columnAt[c])] + "'";
                    break;
                }
            CameraSample sample;
            if (reason.empty()) {
                sample.timeSeconds = v[0];
                sample.eye = {v[1], v[2], v[3]};
                const glm::dvec3 forward{v[4], v[5], v[6]}, up{v[7], v[8], v[9]};
                sample.fovDegrees = v[10];
                if (exposureGiven) sample.exposureStops = v[kExposureColumn];
                if (overlayGiven) sample.overlayOpacity = v[kOverlayColumn];
                if (overlayGiven && !(v[kOverlayColumn] >= 0.0 && v[kOverlayColumn] <= 1.0))
                    reason = "overlay_opacity: expected 0 to 1, got " +
                             fields[size_t(columnAt[kOverlayColumn])];
                else if (!(glm::length(forward) > 0.0))
                    reason = "forward: must not be zero";
                else if (!(glm::length(glm::cross(glm::normalize(forward), up)) >
                           1e-9 * glm::length(up)))
                    reason = "up: must not be zero or parallel to forward";
                else if (!(sample.fovDegrees >= 0.01 && sample.fovDegrees <= 179.0))
                    reason = "fov_deg: expected 0.01 to 179 degrees, got " +
                             fields[size_t(columnAt[10])];
                else if (!result.samples.empty() &&
                         !(sample.timeSeconds > result.samples.back().timeSeconds))
                    reason = "time_s: must increase from row to row (the previous row has " +
                             std::to_string(result.samples.back().timeSeconds) + ")";
                if (reason.empty()) {
                    sample.forward = std::fabs(glm::length(forward) - 1.0) < kUnitTolerance
                                         ? forward
                                         : glm::normalize(forward);
                    const bool upUnitOrthogonal =
                        std::fabs(glm::length(up) - 1.0) < kUnitTolerance &&
                        std::fabs(glm::dot(up, sample.forward)) < kUnitTolerance;
                    sample.up =
                        upUnitOrthogonal
                            ? up
                            : glm::normalize(up - glm::dot(up, sample.forward) * sample.forward);
                }
            }
            if (!reason.empty()) {
                if (firstRowError.empty()) firstRowError = location(path, line) + ": " + reason;
                return false;
            }
            result.samples.push_back(sample);
            return true;
        });
    if (!fileError.empty())
        result.error = fileError;
    else if (stats.rowsRejected > 0)
        result.error = !firstRowError.empty() ? firstRowError : stats.rejections.front();
    else if (result.samples.empty())
        result.error = path + ": no camera rows after the header (" + kHeader + ")";
    if (!result.error.empty()) result.samples.clear();
    return result;
}

std::string cameraPathText(const std::vector<CameraSample>& samples, const std::string& comment)
{
    std::string text;
    if (!comment.empty()) text += "# " + comment + "\n";
    text += std::string(kHeader) + "\n";
    char row[512];
    for (const CameraSample& s : samples) {
        std::snprintf(row, sizeof row,
                      "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,",
                      s.timeSeconds, s.eye.x, s.eye.y, s.eye.z, s.forward.x, s.forward.y,
                      s.forward.z, s.up.x, s.up.y, s.up.z, s.fovDegrees);
        text += row;
        if (s.exposureStops) {
            std::snprintf(row, sizeof row, "%.17g", *s.exposureStops);
            text += row;
        }
        text += ",";
        if (s.overlayOpacity) {
            std::snprintf(row, sizeof row, "%.17g", *s.overlayOpacity);
            text += row;
        }
        text += "\n";
    }
    return text;
}

}  // namespace nebula
