// SPDX-License-Identifier: BSD-3-Clause
// Look-up cost (docs/results/2026-12-15-table-generation.md): ns per look-up through the paper, exact48 and exact96 schemes
// and the uncompressed r^8 table, on uniformly random tuples and on the cells of a real volume
// quantized to r, all tables mapped and warm, measured side by side in one run.
//   lookup_bench [--r 8] [--volume PATH --iso L --step S] [--repeats N]
// Quantization of the volume (enough for a benchmark; the renderer has its own): with
// d = (x - iso) / step, q = min(r-1, floor(l') + 1 + floor(d)) when d > 0, else
// max(0, floor(l') - floor(-d)), so that q > l' exactly when x > iso.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "bench/bench_util.h"
#include "common/json.h"
#include "formats/volume/volume.h"
#include "tablegen/generate.h"

using namespace isoplane;

namespace {

std::string writeTable(const std::string& dir, int r, Scheme s) {
    const std::string path = dir + "/" + standardTableName(r, Method::EdgeCrossings, s, midpointLevel(r));
    generateTableFile(path, s, r, Method::EdgeCrossings, midpointLevel(r), 0, 2);  // uncompressed: mapped in place
    return path;
}

std::vector<uint8_t> volumeCells(const std::string& path, double iso, double step, int r, bool surface_only) {
    const Volume vol = loadVolume(path);
    const size_t X = vol.dims[0], Y = vol.dims[1], Z = vol.dims[2];
    const double level = midpointLevel(r);
    const int below = int(std::floor(level)), above = below + 1;
    auto quantize = [&](double x) {
        const double d = (x - iso) / step;
        return uint8_t(d > 0 ? std::min(r - 1, above + int(std::floor(d))) : std::max(0, below - int(std::floor(-d))));
    };
    std::vector<uint8_t> q(vol.voxelCount());
    for (size_t z = 0, i = 0; z < Z; ++z)
        for (size_t y = 0; y < Y; ++y)
            for (size_t x = 0; x < X; ++x, ++i) q[i] = quantize(vol.value(x, y, z));
    std::vector<uint8_t> cells;
    for (size_t z = 0; z + 1 < Z; ++z)
        for (size_t y = 0; y + 1 < Y; ++y)
            for (size_t x = 0; x + 1 < X; ++x) {
                uint8_t v[8];
                bool hi = false, lo = false;
                for (int k = 0; k < 8; ++k) {
                    v[k] = q[(x + ((k >> 2) & 1)) + X * ((y + ((k >> 1) & 1)) + Y * (z + (k & 1)))];
                    (v[k] > level ? hi : lo) = true;
                }
                if (surface_only && !(hi && lo)) continue;
                cells.insert(cells.end(), v, v + 8);
            }
    return cells;
}

}  // namespace

int main(int argc, char** argv) {
    int r = 8, repeats = 7;
    std::string volume = std::string(ISOPLANE_SHARED_DATA) + "/engine/engine.nhdr";
    double iso = 80, step = 8;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--r")) r = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--volume")) volume = argv[i + 1];
        else if (!std::strcmp(argv[i], "--iso")) iso = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--step")) step = std::atof(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    }
    char dir_template[] = "/tmp/lookup-bench-XXXXXX";
    const std::string dir = mkdtemp(dir_template);

    struct Set {
        std::string name;
        std::vector<uint8_t> tuples;
    };
    std::vector<Set> sets;
    {
        std::mt19937_64 rng(1);
        Set uniform{"uniform", std::vector<uint8_t>(8 * 4000000)};
        for (auto& x : uniform.tuples) x = uint8_t(rng() % uint64_t(r));
        sets.push_back(std::move(uniform));
    }
    try {
        sets.push_back({"volume_surface_cells", volumeCells(volume, iso, step, r, true)});
        sets.push_back({"volume_all_cells", volumeCells(volume, iso, step, r, false)});
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lookup_bench: skipping the volume sets: %s\n", e.what());
    }

    std::vector<Scheme> schemes = {Scheme::Paper, Scheme::Exact48};
    if (r % 2 == 0) schemes.push_back(Scheme::Exact96);
    if (r <= 8) schemes.push_back(Scheme::Full);  // 16 bytes x r^8: 268 MB at r = 8
    std::vector<Table> tables;
    for (Scheme s : schemes) tables.push_back(Table::open(writeTable(dir, r, s), Verify::Structure));

    for (const Set& set : sets) {
        const size_t n = set.tuples.size() / 8;
        std::vector<double> ns(schemes.size()), batch_ns(schemes.size());
        for (size_t k = 0; k < schemes.size(); ++k) {
            const Table& table = tables[k];
            double sink = 0;
            auto pass = [&] {
                for (size_t i = 0; i < n; ++i) sink += table.lookup(&set.tuples[8 * i]).area;
            };
            pass();  // warm: map the pages this set touches
            ns[k] = 1e9 * isoplane_bench::medianSeconds(repeats, pass) / double(n);
            std::vector<Isoplane> out(n);
            auto batch = [&] {
                table.lookupBatch(set.tuples.data(), n, out.data());
                sink += out[n / 2].area;
            };
            batch_ns[k] = 1e9 * isoplane_bench::medianSeconds(repeats, batch) / double(n);
            json::Object line;
            line.add("bench", "lookup").add("r", r).add("tuples", set.name).add("count", n);
            line.add("scheme", schemeName(schemes[k])).add("ns_per_lookup", ns[k], "%.2f");
            line.add("ns_per_batched_lookup", batch_ns[k], "%.2f").add("checksum", sink, "%.6g");
            std::puts(line.text().c_str());
        }
        auto find = [&](const std::vector<double>& v, Scheme s) {
            for (size_t k = 0; k < schemes.size(); ++k)
                if (schemes[k] == s) return v[k];
            return 0.0;
        };
        for (const auto* v : {&ns, &batch_ns}) {
            const double full = find(*v, Scheme::Full), exact96 = find(*v, Scheme::Exact96);
            json::Object line;
            line.add("bench", "lookup_ratio").add("r", r).add("tuples", set.name).add("mode", v == &ns ? "single" : "batch");
            line.add("exact48_over_paper", find(*v, Scheme::Exact48) / find(*v, Scheme::Paper), "%.3f");
            line.add("exact48_over_full", full > 0 ? find(*v, Scheme::Exact48) / full : 0.0, "%.3f");
            line.add("exact96_over_paper", exact96 > 0 ? exact96 / find(*v, Scheme::Paper) : 0.0, "%.3f");
            std::puts(line.text().c_str());
        }
        std::fflush(stdout);
    }
    (void)std::system(("rm -rf '" + dir + "'").c_str());
    return 0;
}
