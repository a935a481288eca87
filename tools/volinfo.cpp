// SPDX-License-Identifier: BSD-3-Clause
// volinfo: what isoplane reads from a volume file, as one JSON object on standard output.
#include "formats/volume/builtin.h"
#include "formats/volume/registry.h"
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/cli_args.h"
#include "common/json.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

using namespace isoplane;

namespace {

// "X,Y,Z" or similar: exactly `count` comma-separated finite numbers, whole and >= 0 when T is
// an integer type; UsageError naming the option otherwise.
template <class T>
std::vector<T> parseList(const std::string& option, const std::string& text, size_t count) {
    std::vector<T> out;
    for (const std::string& part : cli::split(text, ',')) {
        const double v = cli::parseBoundedNumber(option, part, std::is_integral<T>::value ? 0 : -HUGE_VAL, HUGE_VAL);
        if (std::is_integral<T>::value && (v != std::floor(v) || v > 9e15))
            throw cli::UsageError("option " + option + ": '" + text + "' must list whole numbers");
        out.push_back(T(v));
    }
    if (out.size() != count)
        throw cli::UsageError("option " + option + " needs " + std::to_string(count) + " comma-separated values");
    return out;
}

// Kept out of main: GCC compiles main, which runs once, for size and would not vectorize this.
template <class T> __attribute__((noinline)) void range(const T* s, size_t n, double* lo, double* hi) {
    T mn = std::numeric_limits<T>::max(), mx = std::numeric_limits<T>::lowest();
    for (size_t i = 0; i < n; ++i) {
        // std::min(mn, NaN) is mn, so NaN samples are skipped; the form vectorizes.
        mn = std::min(mn, s[i]);
        mx = std::max(mx, s[i]);
    }
    *lo = mn <= mx ? double(mn) : NAN;
    *hi = mn <= mx ? double(mx) : NAN;
}

void valueRange(const Volume& v, double* lo, double* hi) {
    const size_t n = v.voxelCount();
    visitScalar(v.type, [&](auto tag) { range(v.as<typename decltype(tag)::type>(), n, lo, hi); });
}

// Where the file placed its samples and what the reader did (formats/volume/SPEC.md, "Orientation").
std::string orientationJson(const VolumeOrientation& o) {
    const json::Spacing compact = json::Spacing::Compact;
    json::Object j(compact);
    j.add("source", o.source).add("frame", o.frame).add("file_axes", o.file_axes).add("reoriented", o.reoriented);
    j.addJson("origin", json::array({json::shortestNumber(o.origin[0]), json::shortestNumber(o.origin[1]),
                                     json::shortestNumber(o.origin[2])},
                                    compact));
    return j.text();
}

std::string volumeJson(const Volume& v, double lo, double hi, double load_s, double range_s) {
    const json::Spacing compact = json::Spacing::Compact;
    json::Object o(compact);
    o.add("source", v.source)
        .addJson("dims", json::array({std::to_string(v.dims[0]), std::to_string(v.dims[1]), std::to_string(v.dims[2])},
                                     compact))
        .add("type", scalarTypeName(v.type))
        .addJson("spacing", json::array({json::shortestNumber(v.spacing[0]), json::shortestNumber(v.spacing[1]),
                                         json::shortestNumber(v.spacing[2])},
                                        compact))
        .add("bytes", (unsigned long long)v.byteCount())
        .add("mapped", v.mapped)
        .addJson("min", json::shortestNumber(lo))
        .addJson("max", json::shortestNumber(hi))
        .addJson("value_scale", json::shortestNumber(v.value_scale))
        .addJson("value_offset", json::shortestNumber(v.value_offset))
        .addJson("physical_min", json::shortestNumber(v.physicalValue(lo)))
        .addJson("physical_max", json::shortestNumber(v.physicalValue(hi)))
        .addJson("orientation", orientationJson(v.orientation))
        .add("load_s", load_s, "%.6f")
        .add("range_s", range_s, "%.6f");
    return o.text();
}

void addRawOptions(cli::Parser& p, VolumeLoadOptions& options, bool& have_dims, bool& have_type) {
    p.value("--raw-dims", "X,Y,Z", "samples per axis of a raw file", [&](const std::string& o, const std::string& v) {
         const std::vector<size_t> d = parseList<size_t>(o, v, 3);
         if (d[0] < 1 || d[1] < 1 || d[2] < 1) throw cli::UsageError("option " + o + ": dimensions must be positive");
         options.raw.dims = {d[0], d[1], d[2]};
         have_dims = true;
     })
        .value("--raw-type", "T", scalarTypeNameList() + " (or uchar, short, ...)",
               [&](const std::string& o, const std::string& v) {
                   if (!parseScalarType(v, &options.raw.type))
                       throw cli::UsageError("option " + o + ": unknown type '" + v + "'");
                   have_type = true;
               })
        .value("--raw-spacing", "A,B,C", "spacing of a raw file (default 1,1,1)",
               [&](const std::string& o, const std::string& v) {
                   const std::vector<double> s = parseList<double>(o, v, 3);
                   options.raw.spacing = {s[0], s[1], s[2]};
               })
        .flag("--raw-big-endian", "the raw samples are big-endian", &options.raw.big_endian)
        .count("--raw-header-bytes|--raw-header", "N", "bytes to skip before the raw samples", &options.raw.header_bytes,
               0, uint64_t(1) << 53);
}

int run(int argc, char** argv) {
    std::string file;
    VolumeLoadOptions options;
    bool have_dims = false, have_type = false;
    cli::Parser p("volinfo", "volinfo FILE [options]",
                  "Prints the dims, scalar type, spacing, value range (stored and physical), orientation and\n"
                  "storage (mapped or in memory) of a\n"
                  "volume as JSON. FILE is one of " + volumeFormatsHelp(31, 100) + "\n(--raw-dims and --raw-type).");
    p.positional("FILE", &file);
    addRawOptions(p, options, have_dims, have_type);
    p.action("--no-mmap", "read into memory even when the file could be mapped", [&] { options.allow_mmap = false; });
    if (!p.parse(argc, argv)) return 0;
    if (have_dims != have_type) throw cli::UsageError("a raw layout needs both --raw-dims and --raw-type");
    options.have_raw_layout = have_dims;

    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const Volume v = loadVolumeOrBuiltin(file, options);
    const auto t1 = Clock::now();
    double lo = 0, hi = 0;
    valueRange(v, &lo, &hi);
    const auto t2 = Clock::now();
    const double load_s = std::chrono::duration<double>(t1 - t0).count();
    std::puts(volumeJson(v, lo, hi, load_s, std::chrono::duration<double>(t2 - t1).count()).c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("volinfo");
    return cli::runTool("volinfo", argc, argv, run);
}
