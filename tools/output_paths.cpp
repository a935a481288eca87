// SPDX-License-Identifier: BSD-3-Clause
// Outputs that would replace inputs or each other (output_paths.h).
#include "tools/output_paths.h"

#include <sys/stat.h>

#include <climits>
#include <cstdlib>
#include <map>
#include <unordered_map>

#include "runtime/isoplane.h"

namespace isoplane {
namespace cli {
namespace {

// What makes two names the same file: (device, inode) of an existing file, else the resolved
// folder and the name in it.
struct FileKey {
    bool exists = false;
    dev_t dev = 0;
    ino_t ino = 0;
    std::string name;  // without an existing file: the resolved folder + "/" + the last component
    bool operator<(const FileKey& o) const {
        if (exists != o.exists) return exists < o.exists;
        if (exists) return dev != o.dev ? dev < o.dev : ino < o.ino;
        return name < o.name;
    }
};

class Identifier {
public:
    FileKey key(const std::string& path) {
        FileKey k;
        struct stat st {};
        if (::stat(path.c_str(), &st) == 0) {
            k.exists = true, k.dev = st.st_dev, k.ino = st.st_ino;
            return k;
        }
        const size_t slash = path.rfind('/');
        const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
        const std::string last = slash == std::string::npos ? path : path.substr(slash + 1);
        k.name = resolved(folder) + "/" + last;
        return k;
    }

private:
    // The folder with its links resolved, or as written when it does not resolve (the write
    // will fail there anyway).
    const std::string& resolved(const std::string& folder) {
        auto it = folders_.find(folder);
        if (it != folders_.end()) return it->second;
        char buf[PATH_MAX];
        const char* real = ::realpath(folder.c_str(), buf);
        return folders_.emplace(folder, real ? std::string(real) : folder).first->second;
    }
    std::unordered_map<std::string, std::string> folders_;
};

std::string named(const CommandFile& f) { return f.role + " " + f.path; }

}  // namespace

void refuseOutputsOverInputs(const std::vector<CommandFile>& inputs, const std::vector<CommandFile>& outputs) {
    Identifier id;
    std::map<FileKey, const CommandFile*> in, out;
    for (const CommandFile& f : inputs)
        if (!f.path.empty()) in.emplace(id.key(f.path), &f);
    for (const CommandFile& f : outputs) {
        if (f.path.empty()) continue;
        const FileKey k = id.key(f.path);
        auto hit = in.find(k);
        if (hit != in.end())
            throw Error(named(f) + " is the same file as " + named(*hit->second) +
                        ": writing it would replace an input of the command; nothing was written (choose another name)");
        auto twice = out.emplace(k, &f);
        if (!twice.second)
            throw Error(named(f) + " is the same file as " + named(*twice.first->second) +
                        ": one output would replace the other; nothing was written (choose another name)");
    }
}

}  // namespace cli
}  // namespace isoplane
