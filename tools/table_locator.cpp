// Standard table paths and the in-process build of a missing standard table.
#include "tools/table_locator.h"

#include <cstdlib>
#include <sys/stat.h>

#include "formats/file_io.h"
#include "tablegen/generate.h"

namespace isoplane {
namespace {

bool fileExists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level) {
    std::string d = dir.empty() ? "." : dir;
    if (d.back() != '/') d += '/';
    return d + standardTableName(r, method, scheme, level);
}

std::string defaultTableDir() {
    const char* env = std::getenv("ISOPLANE_TABLES");
    if (env && *env) return env;
    return ISOPLANE_DEFAULT_TABLE_DIR;
}

std::string ensureStandardTable(const std::string& dir, int r, Method method, Scheme scheme, double level,
                                int threads, const std::function<void(const std::string& path)>& on_build) {
    const std::string path = standardTablePath(dir, r, method, scheme, level);
    if (fileExists(path)) return path;
    if (on_build) on_build(path);
    try {
        makeFolders(dir.empty() ? "." : dir, "the tables folder");
        generateTableFile(path, scheme, r, method, level, kStandardZstdLevel, threads);
    } catch (const Error& e) {
        throw Error("The table '" + path + "' does not exist and could not be built: " + e.what());
    }
    return path;
}

}  // namespace isoplane
