// SPDX-License-Identifier: BSD-3-Clause
// Opens the table given on the command line and looks up one 8-tuple with the C++ API:
//   lookup_cpp TABLE v0 v1 v2 v3 v4 v5 v6 v7
#include <cstdio>
#include <cstdlib>

#include <isoplane/isoplane.h>

int main(int argc, char** argv) {
    if (argc != 10) {
        std::fprintf(stderr, "usage: %s TABLE v0 v1 v2 v3 v4 v5 v6 v7\n", argv[0]);
        return 2;
    }
    try {
        const isoplane::Table table = isoplane::Table::open(argv[1]);
        const isoplane::TableInfo& info = table.info();
        uint8_t v[8];
        for (int i = 0; i < 8; ++i) {
            const int value = std::atoi(argv[2 + i]);
            if (value < 0 || value >= info.r) {
                std::fprintf(stderr, "value %d is outside 0..%d\n", value, info.r - 1);
                return 2;
            }
            v[i] = uint8_t(value);
        }
        const isoplane::LookupResult got = table.lookupFull(v);
        std::printf("isoplane %s r %d level %g %s %s entries %llu\n", isoplane::version(), info.r, info.level,
                    isoplane::methodName(info.method), isoplane::schemeName(info.scheme),
                    (unsigned long long)info.entries);
        std::printf("entry %u area %.9g normal %.9g %.9g %.9g residual %.9g flags %u\n", (unsigned)got.entry,
                    got.plane.area, got.plane.normal[0], got.plane.normal[1], got.plane.normal[2], got.residual,
                    (unsigned)got.flags);
    } catch (const isoplane::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
