#include "data/SyntheticGalaxy.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "data/InputError.h"
#include "data/TemporaryFiles.h"
#include "physics/coordinates.h"
#include "physics/photometry_stars.h"
#include "physics/scattering_table.h"

namespace nebula {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Bahcall & Soneira 1980, eq. 2 with table 1's disc parameters (the header has the citation).
double bahcallSoneiraPhi(double M)
{
    constexpr double kMStar = 1.28, kAlpha = 0.74, kBeta = 0.04, kInvDelta = 3.40;
    const double m = std::min(M, 15.0);  // flat beyond +15
    const double delta = 1.0 / kInvDelta;
    return std::pow(10.0, kBeta * m) /
           std::pow(1.0 + std::pow(10.0, -(kAlpha - kBeta) * delta * (m - kMStar)), kInvDelta);
}

constexpr double kLfMin = -6.0, kLfMax = 16.5, kLfStep = 0.005;

// Cumulative luminosity function on a fine grid, normalised; inverted by bisection.
struct LuminosityTable {
    std::vector<double> cdf;  // cdf[k]: fraction brighter than kLfMin + k * kLfStep
    LuminosityTable()
    {
        const int n = int(std::lround((kLfMax - kLfMin) / kLfStep));
        cdf.assign(size_t(n) + 1, 0.0);
        for (int k = 1; k <= n; ++k) {
            const double m = kLfMin + (k - 0.5) * kLfStep;
            cdf[size_t(k)] = cdf[size_t(k) - 1] + bahcallSoneiraPhi(m) * kLfStep;
        }
        const double total = cdf.back();
        for (double& c : cdf) c /= total;
    }
    // M_V with cdf(M) = u, restricted to cdf >= uMin (the bulge's cut).
    double sample(double u) const
    {
        const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
        const size_t k =
            size_t(std::clamp<std::ptrdiff_t>(it - cdf.begin(), 1, std::ptrdiff_t(cdf.size()) - 1));
        const double c0 = cdf[k - 1], c1 = cdf[k];
        const double f = c1 > c0 ? (u - c0) / (c1 - c0) : 0.5;
        return kLfMin + (double(k - 1) + f) * kLfStep;
    }
    double at(double M) const
    {
        const double x = std::clamp((M - kLfMin) / kLfStep, 0.0, double(cdf.size() - 1));
        const size_t k = std::min(size_t(x), cdf.size() - 2);
        return cdf[k] + (cdf[k + 1] - cdf[k]) * (x - double(k));
    }
};

const LuminosityTable& luminosityTable()
{
    static const LuminosityTable table;  // immutable once built (thread-safe static init)
    return table;
}

// Main-sequence B-V by M_V, Pecaut & Mamajek 2013 table 5 (dwarfs), a few points of it.
double mainSequenceBv(double M)
{
    static constexpr std::array<std::array<double, 2>, 17> kTable{{{-5.8, -0.30},
                                                                   {-3.5, -0.26},
                                                                   {-1.1, -0.17},
                                                                   {0.5, -0.05},
                                                                   {1.1, 0.00},
                                                                   {2.0, 0.20},
                                                                   {2.5, 0.30},
                                                                   {3.5, 0.44},
                                                                   {4.4, 0.58},
                                                                   {4.83, 0.65},
                                                                   {5.6, 0.76},
                                                                   {6.2, 0.86},
                                                                   {7.0, 1.00},
                                                                   {8.0, 1.20},
                                                                   {9.0, 1.40},
                                                                   {12.0, 1.60},
                                                                   {16.5, 2.00}}};
    if (M <= kTable.front()[0]) return kTable.front()[1];
    for (size_t k = 1; k < kTable.size(); ++k)
        if (M <= kTable[k][0]) {
            const double f = (M - kTable[k - 1][0]) / (kTable[k][0] - kTable[k - 1][0]);
            return kTable[k - 1][1] + f * (kTable[k][1] - kTable[k - 1][1]);
        }
    return kTable.back()[1];
}

// Fraction of disc stars of this M_V that are giants (the header's rough mix).
double discGiantFraction(double M)
{
    if (M >= 3.5 || M < -4.0) return 0.0;
    if (M >= 1.0) return 0.6 * (3.5 - M) / 2.5;
    if (M >= -1.0) return 0.6;
    return 0.6 - 0.1 * (-1.0 - M);  // 0.3 at M_V = -4
}

double giantBv(double M) { return std::clamp(0.9 + 0.175 * (1.0 - M), 0.85, 1.6); }

struct Stream {
    uint64_t state;
    double uniform() { return double(splitMix64(state) >> 11) * 0x1.0p-53; }
    double open() { return (double(splitMix64(state) >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
    double gaussian()
    {
        const double r = std::sqrt(-2.0 * std::log(open()));
        return r * std::cos(2.0 * kPi * uniform());
    }
};

}  // namespace

double galaxyLuminosityCdf(double absMag) { return luminosityTable().at(absMag); }

void galaxyRootCube(const GalaxyModel& model, glm::dvec3& centre, double& halfSize)
{
    // The galactic centre seen from the Sun: x toward it, the plane sunHeight below.
    centre = galacticToIcrs(glm::dvec3(model.sunDistancePc, 0.0, -model.sunHeightPc));
    const double disc = std::hypot(model.discMaxRadiusPc, model.discMaxHeightPc);
    const double bulge = model.bulgeMaxRadiusPc;
    // Any rotation of a shape within radius r fits the cube of half-size r.
    halfSize = std::max(disc, bulge) * (1.0 + 1e-6);
}

StarOctreeInputStar syntheticGalaxyStar(const GalaxyModel& model, uint64_t seed, uint64_t index)
{
    uint64_t seedState = seed;
    Stream rng{splitMix64(seedState) ^ (index * 0x9E3779B97F4A7C15ull)};
    splitMix64(rng.state);  // decorrelate neighbouring indices once more
    const bool bulge = rng.uniform() < model.bulgeFraction;
    glm::dvec3 gc;  // galactocentric: x from the Sun's side toward the centre, z to the NGP
    if (!bulge) {
        double R, z;
        do {  // surface density R exp(-R/h) dR: a Gamma(2) variate
            R = -model.discScaleLengthPc * std::log(rng.open() * rng.open());
        } while (R > model.discMaxRadiusPc);
        do {
            z = -model.discScaleHeightPc * std::log(rng.open());
        } while (z > model.discMaxHeightPc);
        if (rng.uniform() < 0.5) z = -z;
        const double phi = 2.0 * kPi * rng.uniform();
        gc = {R * std::cos(phi), R * std::sin(phi), z};
    } else {
        double m;
        do {  // m^2 exp(-m/a) dm: a Gamma(3) variate
            m = -model.bulgeScalePc * std::log(rng.open() * rng.open() * rng.open());
        } while (m > model.bulgeMaxRadiusPc);
        const double cosTheta = 2.0 * rng.uniform() - 1.0;
        const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
        const double phi = 2.0 * kPi * rng.uniform();
        gc = {m * sinTheta * std::cos(phi), m * sinTheta * std::sin(phi),
              m * cosTheta * model.bulgeAxisRatio};
    }
    // The Sun sits at gc (-sunDistance, 0, sunHeight).
    const glm::dvec3 helio(gc.x + model.sunDistancePc, gc.y, gc.z - model.sunHeightPc);

    const LuminosityTable& lf = luminosityTable();
    const double uMin = bulge ? lf.at(-2.0) : 0.0;
    const double M = lf.sample(uMin + (1.0 - uMin) * rng.uniform());
    double bv;
    const double giantDraw = rng.uniform();
    if (bulge ? M < 4.0 : giantDraw < discGiantFraction(M))
        bv = giantBv(M);
    else if (!bulge && M < -4.0 && giantDraw < 0.3)
        bv = 1.6;  // a red supergiant
    else
        bv = mainSequenceBv(M);
    bv = std::clamp(bv + 0.04 * rng.gaussian(), kBvMin, kBvMax);

    StarOctreeInputStar s;
    s.positionPc = galacticToIcrs(helio);
    s.absMag = float(M);
    s.bv = float(bv);
    s.id = index;
    return s;
}

namespace {

// A star as spilled: exactly as generated (floats here would make the file depend on the cells).
struct SpillRecord {
    double x, y, z;
    float absMag, bv;
    uint64_t id;
};
static_assert(sizeof(SpillRecord) == 40);

uint64_t peakResidentBytes()
{
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    return uint64_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

struct SpillFiles {
    std::vector<std::string> paths;
    std::vector<std::FILE*> files;
    ~SpillFiles()
    {
        for (std::FILE* f : files)
            if (f) std::fclose(f);
        for (const std::string& p : paths) std::remove(p.c_str());
    }
};

}  // namespace

GalaxyWriteStats writeSyntheticGalaxy(const std::string& path, const GalaxyModel& model,
                                      const GalaxyWriteOptions& options)
{
    namespace fs = std::filesystem;
    if (options.cellDepth < 0 || options.cellDepth > 5)
        throw InputError("cell depth " + std::to_string(options.cellDepth) + ": expected 0..5");
    if (options.count == 0 || options.count > (uint64_t(1) << 36))
        throw InputError("--count: expected 1..2^36 stars");
    const uint32_t cap = options.capacity;
    const int D = options.cellDepth;
    const int side = 1 << D;
    const size_t cells = size_t(side) * side * side;
    const size_t perCellCandidates = size_t(cap) * size_t(std::max(D, 1));

    glm::dvec3 rootCentre;
    double rootHalf;
    galaxyRootCube(model, rootCentre, rootHalf);
    // A star's cell by the same comparisons the writer's octants make (octantOf down D levels
    // from the root, childCentre): a star on a boundary lands where buildSubtree would put it.
    auto cellOf = [&](const glm::dvec3& p) {
        glm::dvec3 centre = rootCentre;
        double half = rootHalf;
        int ix = 0, iy = 0, iz = 0;
        for (int d = 0; d < D; ++d) {
            const int octant = octantOf(centre, p);
            ix = ix << 1 | (octant & 1);
            iy = iy << 1 | (octant >> 1 & 1);
            iz = iz << 1 | (octant >> 2 & 1);
            centre = childCentre(centre, half, octant);
            half *= 0.5;
        }
        return size_t(ix) + size_t(iy) * size_t(side) + size_t(iz) * size_t(side) * size_t(side);
    };

    const fs::path out(path);
    const std::string directory = out.has_parent_path() ? out.parent_path().string() : ".";
    removeStaleTemporaries(directory);
    SpillFiles spill;
    spill.paths.resize(cells);
    spill.files.assign(cells, nullptr);
    std::vector<uint64_t> cellCount(cells, 0);
    std::vector<std::vector<StarOctreeInputStar>> candidates(cells);
    auto openSpill = [&](size_t c) {
        spill.paths[c] = (fs::path(directory) / ("." + out.filename().string() + ".cell" +
                                                 std::to_string(c) + temporaryMarker()))
                             .string();
        spill.files[c] = std::fopen(spill.paths[c].c_str(), "w+b");
        if (!spill.files[c])
            throw InputError(spill.paths[c] + ": cannot write (" + std::strerror(errno) + ")");
        std::setvbuf(spill.files[c], nullptr, _IOFBF, 1 << 16);
    };

    // Pass 1: generate, spill per cell, keep each cell's brightest candidates (a max-heap by
    // brighterFirst: its top is the faintest kept).
    const uint64_t chunk = 1 << 20;
    for (uint64_t first = 0; first < options.count; first += chunk) {
        const uint64_t last = std::min(options.count, first + chunk);
        for (uint64_t i = first; i < last; ++i) {
            const StarOctreeInputStar s = syntheticGalaxyStar(model, options.seed, i);
            const size_t c = cellOf(s.positionPc);
            const SpillRecord r{s.positionPc.x, s.positionPc.y, s.positionPc.z,
                                s.absMag,       s.bv,           s.id};
            if (!spill.files[c]) openSpill(c);
            if (std::fwrite(&r, sizeof r, 1, spill.files[c]) != 1)
                throw InputError(spill.paths[c] + ": cannot write (" + std::strerror(errno) + ")");
            ++cellCount[c];
            std::vector<StarOctreeInputStar>& heap = candidates[c];
            if (heap.size() < perCellCandidates) {
                heap.push_back(s);
                std::push_heap(heap.begin(), heap.end(), brighterFirst);
            } else if (brighterFirst(s, heap.front())) {
                std::pop_heap(heap.begin(), heap.end(), brighterFirst);
                heap.back() = s;
                std::push_heap(heap.begin(), heap.end(), brighterFirst);
            }
        }
        if (options.progress) options.progress(1, last, options.count);
    }
    for (auto& heap : candidates) std::sort_heap(heap.begin(), heap.end(), brighterFirst);

    GalaxyWriteStats stats;
    writeAtomically(path, [&](const std::string& temporary) {
        StarOctreeWriter writer(temporary, rootCentre, rootHalf, cap);
        std::vector<uint64_t> promoted(cells, 0);
        std::vector<uint32_t> cellNode(cells, 0);
        std::vector<bool> hasNode(cells, false);
        // The levels above the cells, from the candidates (each cell's taken stars are a prefix
        // of its brightness order, and never more than cap * D of them: the candidates suffice).
        std::function<void(uint32_t, int, const std::vector<size_t>&)> top =
            [&](uint32_t node, int depth, const std::vector<size_t>& region) {
                uint64_t remaining = 0;
                for (size_t c : region) remaining += cellCount[c] - promoted[c];
                if (depth == D) {
                    cellNode[region.front()] = node;
                    hasNode[region.front()] = true;
                    return;
                }
                const size_t take = size_t(std::min<uint64_t>(cap, remaining));
                std::vector<std::pair<StarOctreeInputStar, size_t>> pool;
                for (size_t c : region)
                    for (size_t k = size_t(promoted[c]);
                         k < std::min(candidates[c].size(), size_t(promoted[c]) + take); ++k)
                        pool.push_back({candidates[c][k], c});
                if (pool.size() < take)
                    throw std::logic_error("writeSyntheticGalaxy: too few candidates");
                std::partial_sort(
                    pool.begin(), pool.begin() + std::ptrdiff_t(take), pool.end(),
                    [](const auto& a, const auto& b) { return brighterFirst(a.first, b.first); });
                std::vector<StarOctreeInputStar> stars;
                stars.reserve(take);
                for (size_t k = 0; k < take; ++k) {
                    stars.push_back(pool[k].first);
                    ++promoted[pool[k].second];
                }
                writer.fillNode(node, stars.data(), stars.size());
                if (remaining == take) return;
                std::array<std::vector<size_t>, 8> octants;
                const int bit = D - 1 - depth;
                for (size_t c : region) {
                    if (cellCount[c] == promoted[c]) continue;
                    const int ix = int(c % size_t(side)), iy = int(c / size_t(side) % size_t(side)),
                              iz = int(c / (size_t(side) * side));
                    const int octant =
                        ((ix >> bit) & 1) | (((iy >> bit) & 1) << 1) | (((iz >> bit) & 1) << 2);
                    octants[size_t(octant)].push_back(c);
                }
                uint32_t mask = 0;
                for (int o = 0; o < 8; ++o)
                    if (!octants[size_t(o)].empty()) mask |= 1u << o;
                uint32_t child = writer.addChildren(node, mask);
                for (int o = 0; o < 8; ++o)
                    if (mask & (1u << o)) top(child++, depth + 1, octants[size_t(o)]);
            };
        std::vector<size_t> all;
        for (size_t c = 0; c < cells; ++c)
            if (cellCount[c] > 0) all.push_back(c);
        if (D == 0) {
            hasNode[0] = true;
        } else {
            top(0, 0, all);
        }
        candidates.clear();
        candidates.shrink_to_fit();

        // Pass 2: each cell's subtree from its spill, without the stars the levels above took.
        uint64_t done = writer.starsWritten();
        for (size_t c : all) {
            if (cellCount[c] == promoted[c]) continue;
            if (!hasNode[c]) throw std::logic_error("writeSyntheticGalaxy: a cell without a node");
            stats.largestCellStars = std::max(stats.largestCellStars, cellCount[c]);
            std::FILE* f = spill.files[c];
            if (std::fflush(f) != 0 || std::fseek(f, 0, SEEK_SET) != 0)
                throw InputError(spill.paths[c] + ": cannot read back");
            std::vector<StarOctreeInputStar> stars(static_cast<size_t>(cellCount[c]));
            {
                std::vector<SpillRecord> records(std::min<size_t>(stars.size(), 1 << 16));
                size_t at = 0;
                while (at < stars.size()) {
                    const size_t n = std::min(records.size(), stars.size() - at);
                    if (std::fread(records.data(), sizeof(SpillRecord), n, f) != n)
                        throw InputError(spill.paths[c] + ": cannot read back");
                    for (size_t k = 0; k < n; ++k) {
                        const SpillRecord& r = records[k];
                        StarOctreeInputStar& s = stars[at + k];
                        s.positionPc = {r.x, r.y, r.z};
                        s.absMag = r.absMag;
                        s.bv = r.bv;
                        s.id = r.id;
                    }
                    at += n;
                }
            }
            std::fclose(f);
            spill.files[c] = nullptr;
            std::remove(spill.paths[c].c_str());
            std::sort(stars.begin(), stars.end(), brighterFirst);
            stars.erase(stars.begin(), stars.begin() + std::ptrdiff_t(promoted[c]));
            writer.buildSubtree(cellNode[c], std::move(stars));
            done = writer.starsWritten();
            if (options.progress) options.progress(2, done, options.count);
        }
        writer.finish();
        stats.stars = writer.starsWritten();
        stats.nodes = writer.nodeCount();
    });
    std::error_code ec;
    stats.fileBytes = fs::file_size(path, ec);
    stats.peakResidentBytes = peakResidentBytes();
    return stats;
}

}  // namespace nebula
