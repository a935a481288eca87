// Standard table names and the on-demand build through tablegen (isorender issue, item 8).
#include "render/table_locator.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace isoplane {
namespace {

bool fileExists(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string tablegenPath(const std::string& program_path) {
    const size_t slash = program_path.rfind('/');
    if (slash != std::string::npos) {
        std::string candidate = program_path.substr(0, slash + 1) + "tablegen";
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    return "tablegen";
}

}  // namespace

std::string standardTableFileName(int r, Method method, Scheme scheme, double level) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "isoplane-r%d-%s-%s-L%g.iptab", r, methodName(method), schemeName(scheme), level);
    return buf;
}

std::string standardTablePath(const std::string& dir, int r, Method method, Scheme scheme, double level) {
    std::string d = dir.empty() ? "." : dir;
    if (d.back() != '/') d += '/';
    return d + standardTableFileName(r, method, scheme, level);
}

std::string defaultTableDir() {
    const char* env = std::getenv("ISOPLANE_TABLES");
    if (env && *env) return env;
    return ISOPLANE_DEFAULT_TABLE_DIR;
}

std::string ensureStandardTable(const std::string& dir, int r, Method method, Scheme scheme, double level,
                                const std::string& program_path) {
    const std::string path = standardTablePath(dir, r, method, scheme, level);
    if (fileExists(path)) return path;
    const std::string tool = tablegenPath(program_path);
    const std::string r_text = std::to_string(r);
    char level_buf[32];
    std::snprintf(level_buf, sizeof level_buf, "%g", level);
    const std::string level_text = level_buf;
    std::vector<std::string> args = {tool, "--r", r_text, "--method", methodName(method),
                                     "--scheme", schemeName(scheme), "--level", level_text, "--out", dir};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    std::fprintf(stderr, "isorender: building the missing table %s with %s ...\n", path.c_str(), tool.c_str());
    // tablegen's summary goes to our stderr: stdout may carry isorender's --stats JSON.
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
    pid_t pid;
    int rc = ::posix_spawnp(&pid, tool.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw Error("The table '" + path + "' does not exist and tablegen ('" + tool +
                    "') could not be started: " + std::strerror(rc) + ".");
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Error("The table '" + path + "' does not exist and '" + tool + "' failed while building it.");
    if (!fileExists(path))
        throw Error("The table '" + path + "' does not exist, and '" + tool + " --out " + dir +
                    "' finished without writing it (is the level the table's midpoint?).");
    return path;
}

}  // namespace isoplane
