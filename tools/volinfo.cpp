// volinfo: what isoplane reads from a volume file, as one JSON object on standard output.
#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"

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

const char* kUsage =
    "usage: volinfo FILE [options]\n"
    "Prints the dims, scalar type, spacing, value range and storage (mapped or in memory) of a\n"
    "volume as JSON. FILE is a .nhdr/.nrrd, .nii/.nii.gz, FILE.h5:/dataset, builtin:sphere[:N],\n"
    "builtin:marschner-lobb[:N], or a headerless raw file with --raw-dims and --raw-type.\n"
    "  --raw-dims X,Y,Z       samples per axis of a raw file\n"
    "  --raw-type T           int8 uint8 int16 uint16 int32 uint32 float32 float64 (or uchar, short, ...)\n"
    "  --raw-spacing a,b,c    spacing of a raw file (default 1,1,1)\n"
    "  --raw-big-endian       the raw samples are big-endian\n"
    "  --raw-header-bytes N   bytes to skip before the raw samples\n"
    "  --no-mmap              read into memory even when the file could be mapped\n"
    "  --help                 this text\n";

[[noreturn]] void usageError(const std::string& message) {
    std::fprintf(stderr, "volinfo: %s\n%s", message.c_str(), kUsage);
    std::exit(2);
}

template <class T>
std::vector<T> parseList(const std::string& option, const char* text, size_t count) {
    std::vector<T> out;
    const char* p = text;
    while (*p) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || !std::isfinite(v)) usageError(option + " '" + text + "' is not a list of numbers");
        out.push_back(T(v));
        if (std::is_integral<T>::value && (v < 0 || double(out.back()) != v))
            usageError(option + " '" + text + "' must list whole numbers");
        p = end;
        if (*p == ',') ++p;
        else if (*p) usageError(option + " '" + text + "' is not a comma-separated list");
    }
    if (out.size() != count) usageError(option + " needs " + std::to_string(count) + " values");
    return out;
}

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += char(c);
        else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else out += char(c);
    }
    return out + "\"";
}

std::string jsonNumber(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    // The shortest form that reads back as the same double.
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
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
    switch (v.type) {
        case ScalarType::Int8: return range(v.as<int8_t>(), n, lo, hi);
        case ScalarType::UInt8: return range(v.as<uint8_t>(), n, lo, hi);
        case ScalarType::Int16: return range(v.as<int16_t>(), n, lo, hi);
        case ScalarType::UInt16: return range(v.as<uint16_t>(), n, lo, hi);
        case ScalarType::Int32: return range(v.as<int32_t>(), n, lo, hi);
        case ScalarType::UInt32: return range(v.as<uint32_t>(), n, lo, hi);
        case ScalarType::Float32: return range(v.as<float>(), n, lo, hi);
        case ScalarType::Float64: return range(v.as<double>(), n, lo, hi);
    }
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("volinfo");
    std::string file;
    VolumeLoadOptions options;
    bool have_dims = false, have_type = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> const char* {
            if (i + 1 >= argc) usageError(a + " needs a value");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--raw-dims") {
            const std::vector<size_t> d = parseList<size_t>(a, next(), 3);
            options.raw.dims = {d[0], d[1], d[2]};
            have_dims = true;
        } else if (a == "--raw-type") {
            const char* t = next();
            if (!parseScalarType(t, &options.raw.type)) usageError(std::string("unknown --raw-type '") + t + "'");
            have_type = true;
        } else if (a == "--raw-spacing") {
            const std::vector<double> s = parseList<double>(a, next(), 3);
            options.raw.spacing = {s[0], s[1], s[2]};
        } else if (a == "--raw-big-endian") {
            options.raw.big_endian = true;
        } else if (a == "--raw-header-bytes") {
            options.raw.header_bytes = parseList<uint64_t>(a, next(), 1)[0];
        } else if (a == "--no-mmap") {
            options.allow_mmap = false;
        } else if (a.size() > 1 && a[0] == '-') {
            usageError("unknown option '" + a + "'");
        } else if (file.empty()) {
            file = a;
        } else {
            usageError("more than one FILE given");
        }
    }
    if (file.empty()) usageError("no FILE given");
    if (have_dims != have_type) usageError("a raw layout needs both --raw-dims and --raw-type");
    options.have_raw_layout = have_dims;

    try {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        const Volume v = loadVolumeOrBuiltin(file, options);
        const auto t1 = Clock::now();
        double lo = 0, hi = 0;
        valueRange(v, &lo, &hi);
        const auto t2 = Clock::now();
        const double load_s = std::chrono::duration<double>(t1 - t0).count();
        const double range_s = std::chrono::duration<double>(t2 - t1).count();
        std::printf("{\"source\":%s,\"dims\":[%zu,%zu,%zu],\"type\":\"%s\",\"spacing\":[%s,%s,%s],"
                    "\"bytes\":%llu,\"mapped\":%s,\"min\":%s,\"max\":%s,\"value_scale\":%s,"
                    "\"value_offset\":%s,\"load_s\":%.6f,\"range_s\":%.6f}\n",
                    jsonString(v.source).c_str(), v.dims[0], v.dims[1], v.dims[2],
                    scalarTypeName(v.type), jsonNumber(v.spacing[0]).c_str(),
                    jsonNumber(v.spacing[1]).c_str(), jsonNumber(v.spacing[2]).c_str(),
                    static_cast<unsigned long long>(v.byteCount()), v.mapped ? "true" : "false",
                    jsonNumber(lo).c_str(), jsonNumber(hi).c_str(), jsonNumber(v.value_scale).c_str(),
                    jsonNumber(v.value_offset).c_str(), load_s, range_s);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "volinfo: %s\n", e.what());
        return 1;
    }
}
