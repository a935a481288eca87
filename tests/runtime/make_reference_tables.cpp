// SPDX-License-Identifier: BSD-3-Clause
// Writes the tables reference_reader_test.py reads with the SPEC-only Python reader and with the
// runtime: the standard set's files for r = 2..MAX_R (their SHA-256 must be tables/MANIFEST.tsv's,
// which the test checks, so they are the golden files), and one table of every scheme, every
// method, a raw (uncompressed) file, a scene subset and, when the entry-error library is built,
// a file with an entry-errors section.
//   make_reference_tables OUT_DIR [MAX_R]
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "runtime/indexing.h"
#include "tablegen/generate.h"
#if defined(ISOPLANE_HAVE_ENTRY_ERROR)
#include "tablegen/entry_error.h"
#endif

using namespace isoplane;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_reference_tables OUT_DIR [MAX_R]\n");
        return 2;
    }
    const std::string out = argv[1];
    const int max_r = argc > 2 ? std::atoi(argv[2]) : 6;
    try {
        const Method standard_methods[] = {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped};
        for (int r = 2; r <= max_r; ++r)
            for (Method m : standard_methods)
                generateTableFile(out + "/" + standardTableName(r, m, Scheme::Exact48, midpointLevel(r)), Scheme::Exact48,
                                  r, m, midpointLevel(r), kStandardZstdLevel, 2);
        // One per scheme, off the standard level where the scheme allows it.
        generateTableFile(out + "/scheme-full-r3.iptab", Scheme::Full, 3, Method::AllVoxels, 1.25, 3, 2);
        // Named as `tablegen --r 5 --method sans-clamped --scheme paper --level 2.5` names it: SPEC.md's
        // test vectors of the tie rule use it.
        generateTableFile(out + "/" + standardTableName(5, Method::SansClamped, Scheme::Paper, 2.5), Scheme::Paper, 5,
                          Method::SansClamped, 2.5, 3, 2);
        generateTableFile(out + "/scheme-exact48-r5-raw.iptab", Scheme::Exact48, 5, Method::EdgeCrossings, 1.75, 0, 2);
        generateTableFile(out + "/scheme-exact96-r6.iptab", Scheme::Exact96, 6, Method::EdgeCrossings, 2.5, 3, 2);
        generateTableFile(out + "/method-vector-area-r4.iptab", Scheme::Exact48, 4, Method::VectorArea, 1.5, 3, 2);

        // A scene subset: the classes of 3,000 random r = 5 tuples.
        std::mt19937 rng(7);
        std::vector<uint32_t> keys;
        for (int i = 0; i < 3000; ++i) {
            uint8_t v[8];
            for (uint8_t& x : v) x = uint8_t(rng() % 5);
            keys.push_back(tupleKey(v));
        }
        const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 5, 2);
        const GeneratedTable scene = generateSceneTable(e, Method::EdgeCrossings, 2, keys, 2);
        std::vector<SectionPayload> sections = tableSections(scene);
        writeTableFile(out + "/scene-exact48-r5.iptab", scene.params, sections, 3);

#if defined(ISOPLANE_HAVE_ENTRY_ERROR)
        const std::string plain = out + "/errors-source-r3.iptab";
        generateTableFile(plain, Scheme::Exact48, 3, Method::EdgeCrossings, 1, 3, 2);
        const OpenedTableFile f = openTableFile(plain, Verify::Full);
        TableErrorOptions options;
        options.subdivision = 4;
        options.plane_fit_sample = 0;
        writeTableWithErrors(f, computeTableErrors(f, options), kEntryErrorColumns, out + "/entry-errors-r3.iptab", 3);
#endif
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "make_reference_tables: %s\n", ex.what());
        return 1;
    }
    return 0;
}
