// SPDX-License-Identifier: BSD-3-Clause
// Shared by the fuzz targets whose readers take a path (volumes, images): a private folder under
// $TMPDIR (default /tmp) for this process, removed at exit, so that parallel fuzzers (-jobs,
// -workers) never share a file. Also the memory cap that turns a header declaring gigabytes
// into the readers' own error rather than libFuzzer's malloc limit.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace fuzz {

inline const std::string& privateDir() {
    static std::string dir = [] {
        const char* base = std::getenv("TMPDIR");
        std::string pattern = std::string(base && *base ? base : "/tmp") + "/isoplane-fuzz-XXXXXX";
        if (!mkdtemp(&pattern[0])) {
            std::perror("fuzz: mkdtemp");
            std::abort();
        }
        // The readers may leave no file of their own here; the inputs are the only ones.
        static std::string removal = "rm -rf '" + pattern + "'";
        std::atexit([] { (void)std::system(removal.c_str()); });
        return pattern;
    }();
    return dir;
}

// Writes the input to privateDir()/name and returns the path.
inline std::string writeInput(const std::string& name, const uint8_t* data, size_t size) {
    const std::string path = privateDir() + "/" + name;
    // A new file rather than the old one truncated: ext4 (auto_da_alloc) writes a file that was
    // truncated and rewritten back to disk on close, 6 ms per input here, 30 times the run.
    ::unlink(path.c_str());
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) {
        std::perror(path.c_str());
        std::abort();
    }
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return path;
}

// Sample blocks beyond 64 MiB are refused by the volume readers' own check (ISOPLANE_MAX_MEMORY).
inline void capMemory() { setenv("ISOPLANE_MAX_MEMORY", "67108864", 1); }

}  // namespace fuzz
