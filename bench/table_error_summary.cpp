// SPDX-License-Identifier: BSD-3-Clause
// table_error_bench [--r R]: per-entry cost of the table error (tablegen/entry_error.h), one
// JSON line per stage: the trilinear surface at several subdivisions, the surface with
// moments, and the Ceres orthogonal fit, over every exact48 class of r (default 5), one thread.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/json.h"
#include "tablegen/entry_error.h"
#include "tablegen/enumerate.h"
#include "tools/cli_args.h"

using namespace isoplane;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
    try {
        int r = 5;
        for (int i = 1; i < argc; ++i) {
            if (!std::strcmp(argv[i], "--r")) r = cli::parseInt("--r", cli::value(argc, argv, i));
            else throw Error(std::string("unknown option '") + argv[i] + "'");
        }
        if (r < kMinRange || r > 7) throw Error("option --r: use 2..7 (one thread, every class)");
        const double level = midpointLevel(r);
        const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 1);
        std::vector<std::array<double, 8>> tuples(e.entries);
        for (uint64_t i = 0; i < e.entries; ++i) {
            uint8_t t[8];
            e.entryTuple(i, t);
            for (int k = 0; k < 8; ++k) tuples[i][k] = t[k];
        }
        for (int s : {8, 16, 32, 64}) {
            for (bool moments : {false, true}) {
                const auto start = std::chrono::steady_clock::now();
                double area = 0;
                long triangles = 0;
                for (const auto& v : tuples) {
                    const TrilinearSurface surface = trilinearSurface(v.data(), level, s, moments);
                    area += surface.area;
                    triangles += surface.triangles;
                }
                const double t = seconds(start);
                json::Object line;
                line.add("bench", "trilinear_surface").add("r", r).add("subdivision", s).add("moments", moments);
                line.add("entries", (unsigned long long)e.entries).add("us_per_entry", 1e6 * t / e.entries, "%.3f");
                line.add("triangles_per_entry", double(triangles) / e.entries, "%.1f").add("area_sum", area, "%.6f");
                std::puts(line.text().c_str());
            }
        }
        std::vector<TrilinearSurface> surfaces;
        for (const auto& v : tuples) surfaces.push_back(trilinearSurface(v.data(), level, 16, true));
        for (bool with_ceres : {true, false}) {
            const auto start = std::chrono::steady_clock::now();
            uint64_t fitted = 0;
            long iterations = 0;
            double rms = 0;
            for (const TrilinearSurface& s : surfaces) {
                if (s.area <= 0) continue;
                const OrthogonalPlane p = with_ceres ? fitOrthogonalPlane(s.moments, s.vector_area, s.vector_area)
                                                     : orthogonalPlaneClosedForm(s.moments, s.vector_area);
                ++fitted;
                iterations += p.iterations;
                rms += p.rms_distance;
            }
            const double t = seconds(start);
            json::Object line;
            line.add("bench", with_ceres ? "orthogonal_fit_ceres" : "orthogonal_fit_closed_form").add("r", r);
            line.add("fits", (unsigned long long)fitted).add("us_per_fit", 1e6 * t / double(fitted), "%.3f");
            line.add("iterations_per_fit", double(iterations) / double(fitted), "%.1f");
            line.add("mean_rms", rms / double(fitted), "%.6f");
            std::puts(line.text().c_str());
        }
        return 0;
    } catch (const std::exception& ex) {
        std::fprintf(stderr, "table_error_bench: %s\n", ex.what());
        return 1;
    }
}
