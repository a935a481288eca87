// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the volume reader tests: a scratch folder, load errors, and (from
// fuzz/volume_bytes.h, shared with the fuzz seed corpus) file writers, gzip, NIfTI headers.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "fuzz/volume_bytes.h"
#include "runtime/isoplane.h"

namespace volume_test {

using namespace volume_bytes;

// A fresh folder under /tmp, removed with everything in it when the test ends.
struct ScratchDir {
    std::string path;
    ScratchDir() {
        char name[] = "/tmp/isoplane_volume_test_XXXXXX";
        if (!mkdtemp(name)) throw std::runtime_error("mkdtemp failed");
        path = name;
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return path + "/" + name; }
};

// What loading the file says when it is refused ("" when it loads).
inline std::string loadError(const std::string& path) {
    try {
        isoplane::loadVolume(path);
    } catch (const isoplane::Error& e) {
        return e.what();
    }
    return "";
}

inline std::vector<uint8_t> readFile(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return {};
    std::vector<uint8_t> out;
    uint8_t buf[1 << 16];
    size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + got);
    std::fclose(f);
    return out;
}

}  // namespace volume_test
