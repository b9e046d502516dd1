#pragma once
// The nebula file: HDF5 holding a nebula's volume at several resolutions. Layout (version 2),
// documented for users in docs/nebula-file.md and readable by h5py as plain arrays:
//
//   /                  attributes: format = "nebula-sandbox nebula", format_version = 2,
//                      time_steps, channels = "density,emission" or "density,emission,oiii",
//                      creator, provenance, and (optional) command_line, source
//   /level_<n>/        one group per resolution n (finest first: 128, 64, 32, 16), attribute
//                      resolution = n
//   /level_<n>/density, /level_<n>/emission, /level_<n>/oiii (when channels lists it)
//                      IEEE 754 binary16 little-endian, shape [time_steps][n][n][n] (t, z, y,
//                      x: x varies fastest), chunked [1][c][c][c] with c = min(n, 32),
//                      attribute units
//   /time_myr          optional: float64 [time_steps], the time of each step in Myr since the
//                      star switched on (nebula gen --time-steps), strictly increasing
//   /illumination/     optional (nebula prep --scene): stored star light. Attributes method
//                      (the sweep that made it), source, star_names; dataset star_position
//                      float64 [S][3] (unit-cube coordinates of each star)
//   /level_<n>/star_column_<s>
//                      with /illumination, for s = 0..S-1: float32 [time_steps][n][n][n], the
//                      optical column integral of rho ds from star s to each voxel centre
//                      (data/NebulaVolume.h StoredStarColumn), chunked like the channels
//
// Version 1 is version 2 without oiii, command_line and source; both are read.
// Reading validates everything (format, version, levels, shapes, types, values) and rejects a
// bad file with a message naming the file and the dataset or attribute; it never crashes.

#include <memory>
#include <string>
#include <vector>

#include "data/NebulaVolume.h"

namespace nebula {

constexpr int kNebulaFileVersion = 2;        // the version written
constexpr int kNebulaFileOldestVersion = 1;  // the oldest version read
constexpr const char* kNebulaFileFormat = "nebula-sandbox nebula";
// Largest finest level accepted on reading (3 channels x 4 bytes x 1024^3 = 12 GiB in memory).
constexpr int kNebulaFileMaxResolution = 1024;
constexpr int kNebulaFileMaxTimeSteps = 100000;
// Most stars whose light a file stores (each costs a float32 volume per level and step).
constexpr int kNebulaFileMaxStoredStars = 16;
// Largest |coordinate| of a stored star, cube edges: a star 1000 cube edges away lights the
// nebula as a parallel beam; a larger value is a corrupt file, not a star.
constexpr double kNebulaFileMaxStarCoordinate = 1000.0;

// Where a file came from. creator and description exist since version 1 (description is the
// `provenance` attribute); commandLine and source since version 2 (empty: not written).
struct NebulaFileMetadata {
    std::string creator;      // program and version, "nebula 0.1.0"
    std::string description;  // how the data was made: generator or prep parameters
    std::string commandLine;  // the command that wrote the file, as typed
    std::string source;       // the input data: file (and dataset) it was prepared from
    // The time of each step in Myr (the optional /time_myr dataset): empty, or one value per
    // step, finite and strictly increasing.
    std::vector<double> timesMyr;
    // The stored star light (written when the volume's levels carry starColumns): a name per
    // star (or none), and where the stars came from ("scene FILE: nebula NAME, ...").
    std::vector<std::string> starNames;
    std::string starLightSource;
};

// One star whose light a file stores.
struct StoredStarInfo {
    glm::dvec3 positionTex{0.5};
    std::string name;  // "" when the file names none
};

struct NebulaFileInfo {
    int formatVersion = 0;
    int timeSteps = 0;
    std::string channels;
    std::string creator;
    std::string provenance;
    std::string commandLine;  // empty when the file has none (version 1, or not recorded)
    std::string source;       // likewise
    bool hasOiii = false;
    std::vector<int> resolutions;  // finest first
    std::vector<double> timesMyr;  // one per step from /time_myr; empty when the file has none
    // /illumination: the stars whose light every level stores (empty: none stored), the method
    // that made it and where the stars came from.
    std::vector<StoredStarInfo> storedStars;
    std::string starLightMethod;
    std::string starLightSource;
};

// Writes a file of `timeSteps` steps, one step at a time (a long series never has to fit in
// memory), to a temporary beside `path` that commit() renames into place. Destroyed without
// commit() (an error, an exception), it removes the temporary: nothing is left under `path`.
// Every step must have the levels and channels of the first, and the same stored star columns
// (the same stars, on every level, or none anywhere). Throws std::runtime_error naming
// the path on failure.
class NebulaFileWriter {
public:
    NebulaFileWriter(const std::string& path, const NebulaFileMetadata& metadata,
                     int timeSteps = 1);
    ~NebulaFileWriter();
    NebulaFileWriter(const NebulaFileWriter&) = delete;
    NebulaFileWriter& operator=(const NebulaFileWriter&) = delete;

    void writeTimeStep(int step, const NebulaVolume& volume);
    void commit();  // every step must have been written

private:
    struct State;
    std::unique_ptr<State> _state;
};

// One time step, written atomically (see NebulaFileWriter).
void writeNebulaFile(const std::string& path, const NebulaVolume& volume,
                     const NebulaFileMetadata& metadata);
void writeNebulaFile(const std::string& path, const NebulaVolume& volume,
                     const std::string& creator, const std::string& provenance);

struct NebulaFileReadResult {
    NebulaVolume volume;  // time step 0, all levels (oiii filled when the file has it)
    NebulaFileInfo info;
    std::string error;  // empty on success: "file: what is wrong"
    bool ok() const { return error.empty(); }
};

NebulaFileReadResult readNebulaFile(const std::string& path);
// Time step `timeStep` (0-based) instead of 0: the volume of that step, validated the same way;
// an error when the file has fewer steps.
NebulaFileReadResult readNebulaFileTimeStep(const std::string& path, int timeStep);
// One level (resolution n) of one time step: volume.levels holds that level alone. What playback
// streams: a step's finest level, without reading the coarser ones.
NebulaFileReadResult readNebulaFileLevel(const std::string& path, int timeStep, int resolution);
// Attributes and levels only, no voxel data (what `nebula info` needs).
NebulaFileReadResult readNebulaFileInfo(const std::string& path);

// True when the file starts with the HDF5 signature (so `nebula info` can tell file kinds).
bool looksLikeHdf5(const std::string& path);

}  // namespace nebula
