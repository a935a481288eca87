// SPDX-License-Identifier: BSD-3-Clause
// Scalar types, the slow sample accessor, the headerless raw reader and the choice of reader.
#include "formats/volume/volume.h"

#include "formats/volume/readers.h"
#include "formats/volume/registry.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace isoplane {

size_t scalarSize(ScalarType type) {
    return size_t(type) < kScalarTypeCount ? kScalarTypes[size_t(type)].size : 1;
}

const char* scalarTypeName(ScalarType type) {
    return size_t(type) < kScalarTypeCount ? kScalarTypes[size_t(type)].name : "?";
}

bool parseScalarType(const std::string& name, ScalarType* out) {
    for (const ScalarTypeRow& row : kScalarTypes)
        if (name == row.name || name == row.c_name) {
            *out = row.type;
            return true;
        }
    return false;
}

double Volume::value(size_t x, size_t y, size_t z) const {
    if (x >= dims[0] || y >= dims[1] || z >= dims[2] || !data)
        throw Error(source + ": sample (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                    std::to_string(z) + ") is outside the volume.");
    const size_t i = x + dims[0] * (y + dims[1] * z);
    return visitScalar(type, [&](auto tag) { return double(as<typename decltype(tag)::type>()[i]); });
}

namespace {

template <class T>
bool typedRange(const T* p, size_t n, double* lo, double* hi) {
    T a{}, b{};
    bool any = false;
    for (size_t i = 0; i < n; ++i) {
        const T v = p[i];
        if (v != v) continue;  // NaN
        if (!any) a = b = v, any = true;
        a = v < a ? v : a;
        b = v > b ? v : b;
    }
    if (any) *lo = double(a), *hi = double(b);
    return any;
}

}  // namespace

bool sampleRange(const Volume& v, double* lo, double* hi) {
    const size_t n = v.data ? v.voxelCount() : 0;
    return visitScalar(v.type, [&](auto tag) { return typedRange(v.as<typename decltype(tag)::type>(), n, lo, hi); });
}

Volume loadRaw(const std::string& path, const VolumeLoadOptions& options) {
    if (!options.have_raw_layout) {
        std::string recognised;  // every file row's but this one's
        for (const VolumeFormat& f : volumeFormats())
            if (!f.built_in && f.load != loadRaw) recognised += (recognised.empty() ? "" : ", ") + std::string(f.help);
        volume_detail::fail(path, "not one of " + recognised +
                                      ", and no raw layout (dims, type, spacing) was given for a headerless file.");
    }
    const RawLayout& raw = options.raw;
    for (int a = 0; a < 3; ++a)
        if (!(raw.spacing[a] > 0) || raw.spacing[a] > 1e300)
            volume_detail::fail(path, "raw spacing " + std::to_string(raw.spacing[a]) + " on axis " +
                                          std::to_string(a) + " is not a positive number.");
    Volume v;
    v.dims = raw.dims;
    v.spacing = raw.spacing;
    v.type = raw.type;
    v.source = path;
    const uint64_t bytes = volume_detail::checkedByteCount(v.dims, v.type, path, "raw dims");
    struct stat st;
    if (stat(path.c_str(), &st) != 0)
        volume_detail::fail(path, std::string("cannot open: ") + std::strerror(errno) + ".");
    // A shorter file is reported by readSamples as truncated; a longer one means a wrong layout.
    if (S_ISREG(st.st_mode) && uint64_t(st.st_size) > raw.header_bytes + bytes)
        volume_detail::fail(path, "the file holds " + std::to_string(st.st_size) + " bytes but raw dims " +
                                      std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) +
                                      " x " + std::to_string(v.dims[2]) + " " + scalarTypeName(v.type) +
                                      " after " + std::to_string(raw.header_bytes) +
                                      " header bytes describe " +
                                      std::to_string(raw.header_bytes + bytes) + ".");
    volume_detail::SampleSource src;
    src.path = path;
    src.named_as = path;
    src.byte_skip = raw.header_bytes;
    src.big_endian = raw.big_endian;
    src.offset_field = "raw header bytes";
    src.dims_field = "raw dims";
    volume_detail::readSamples(src, options, &v);
    return v;
}

Volume loadVolume(const std::string& path, const VolumeLoadOptions& options) {
    return volumeFormatOf(path, options, false).load(path, options);
}

}  // namespace isoplane
