#pragma once
// The renderer's Monte-Carlo scattering tables: read from the file a scene names, or from a
// cache folder, computed (once, with a progress message) where missing. A table depends only
// on albedo and g, and the default one takes ~8 s on two cores, so it is made once per
// machine, not once per render.
//
// Cache folder: $NEBULA_CACHE_DIR, else $XDG_CACHE_HOME/nebula-sandbox, else
// $HOME/.cache/nebula-sandbox; file scattering-a<albedo>-g<g>-v<version>.exr. A cached file
// that cannot be read or does not match is recomputed and replaced; a cache folder that cannot
// be written only costs the recomputation next time (a warning says so).

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "physics/scattering_table.h"

namespace nebula {

class ScatteringTableCache {
public:
    // quiet: no progress messages on stderr.
    explicit ScatteringTableCache(bool quiet = false);

    // Throws InputError naming `file` when it cannot be read or was made for another albedo
    // or g. Any thread: a table being computed for one (albedo, g) makes only the callers that
    // want that table wait, not those asking for another.
    std::shared_ptr<const ScatteringTable> table(double albedo, double g, const std::string& file);

    static std::string cacheDirectory();
    // The parameters of the tables it computes: ScatteringTableParams' defaults with albedo, g.
    static ScatteringTableParams defaultParams(double albedo, double g);

private:
    using Table = std::shared_ptr<const ScatteringTable>;
    Table loadOrBuild(double albedo, double g) const;

    bool _quiet;
    std::mutex _mutex;  // guards _tables only; never held while a table is read or built
    std::map<std::pair<double, double>, std::shared_future<Table>> _tables;
};

}  // namespace nebula
