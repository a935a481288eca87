// SPDX-License-Identifier: BSD-3-Clause
// Small volume files for the tool tests, written into the test program's temporary folder.
#pragma once

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "tests/test_util.h"

namespace isoplane_test {

// A 12^3 float NRRD of the distance from the centre, with `nan_every`-th samples NaN (0: none;
// 1: every sample).
inline std::string distanceVolume(const std::string& name, int nan_every) {
    const std::string dir = isoplane_test::processTempDir();
    std::vector<unsigned char> bytes;
    for (int i = 0; i < 12 * 12 * 12; ++i) {
        const int x = i % 12, y = i / 12 % 12, z = i / 144;
        float v = std::sqrt(float((x - 5.5) * (x - 5.5) + (y - 5.5) * (y - 5.5) + (z - 5.5) * (z - 5.5)));
        if (nan_every && i % nan_every == 0) v = std::nanf("");
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        bytes.insert(bytes.end(), b, b + 4);
    }
    isoplane_test::writeBytes(dir + "/" + name + ".raw", bytes);
    const std::string header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 12 12\nendian: little\n"
                               "encoding: raw\ndata file: " + name + ".raw\n";
    isoplane_test::writeBytes(dir + "/" + name + ".nhdr", std::vector<unsigned char>(header.begin(), header.end()));
    return dir + "/" + name + ".nhdr";
}

}  // namespace isoplane_test
