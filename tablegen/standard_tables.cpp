// SPDX-License-Identifier: BSD-3-Clause
// Standard table paths, their search order and the in-process build of a missing standard table.
#include "tablegen/standard_tables.h"

#include <algorithm>
#include <cstdlib>
#include <sys/stat.h>
#include <unistd.h>

#include "formats/file_io.h"
#include "tablegen/generate.h"

namespace isoplane {
namespace {

bool fileExists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string environment(const char* name) {
    const char* value = std::getenv(name);
    return value ? value : "";
}

std::string parentFolder(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level) {
    std::string d = dir.empty() ? "." : dir;
    if (d.back() != '/') d += '/';
    return d + standardTableName(r, method, scheme, level);
}

std::string userTableDir() {
    // XDG: a relative XDG_DATA_HOME is invalid and to be ignored.
    const std::string xdg = environment("XDG_DATA_HOME");
    if (!xdg.empty() && xdg[0] == '/') return xdg + "/isoplane/tables";
    const std::string home = environment("HOME");
    if (home.empty()) return "";
    return home + "/.local/share/isoplane/tables";
}

std::string installedTableDir() {
    std::string exe(4096, '\0');
    const ssize_t n = ::readlink("/proc/self/exe", &exe[0], exe.size());
    if (n <= 0 || size_t(n) >= exe.size()) return "";
    exe.resize(size_t(n));
    return parentFolder(parentFolder(exe)) + "/share/isoplane/tables";
}

std::vector<std::string> standardTableSearchPath(const std::string& installed_dir) {
    const std::string env = environment("ISOPLANE_TABLES");
    if (!env.empty()) return {env};
    std::vector<std::string> dirs;
    for (const std::string& d : {userTableDir(), installed_dir})
        if (!d.empty() && std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
    return dirs;
}

std::string standardTableDir(const std::string& dir, int r, Method method, Scheme scheme, double level,
                             const std::string& installed_dir) {
    if (!dir.empty()) return dir;
    const std::vector<std::string> dirs = standardTableSearchPath(installed_dir);
    if (dirs.empty())
        throw Error("no table folder: give --tables DIR or set ISOPLANE_TABLES (HOME and XDG_DATA_HOME are unset)");
    for (const std::string& d : dirs)
        if (fileExists(standardTablePath(d, r, method, scheme, level))) return d;
    return dirs.front();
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
