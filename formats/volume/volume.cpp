// SPDX-License-Identifier: BSD-3-Clause
// Scalar types, the slow sample accessor, the headerless raw reader and the choice of reader.
#include "formats/volume/volume.h"

#include "formats/volume/dicom.h"
#include "formats/volume/npy.h"
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>

namespace isoplane {

size_t scalarSize(ScalarType type) {
    switch (type) {
        case ScalarType::Int8:
        case ScalarType::UInt8: return 1;
        case ScalarType::Int16:
        case ScalarType::UInt16: return 2;
        case ScalarType::Int32:
        case ScalarType::UInt32:
        case ScalarType::Float32: return 4;
        case ScalarType::Float64: return 8;
    }
    return 1;
}

const char* scalarTypeName(ScalarType type) {
    switch (type) {
        case ScalarType::Int8: return "int8";
        case ScalarType::UInt8: return "uint8";
        case ScalarType::Int16: return "int16";
        case ScalarType::UInt16: return "uint16";
        case ScalarType::Int32: return "int32";
        case ScalarType::UInt32: return "uint32";
        case ScalarType::Float32: return "float32";
        case ScalarType::Float64: return "float64";
    }
    return "?";
}

bool parseScalarType(const std::string& name, ScalarType* out) {
    static const struct {
        const char* name;
        ScalarType type;
    } names[] = {
        {"int8", ScalarType::Int8},       {"char", ScalarType::Int8},
        {"uint8", ScalarType::UInt8},     {"uchar", ScalarType::UInt8},
        {"int16", ScalarType::Int16},     {"short", ScalarType::Int16},
        {"uint16", ScalarType::UInt16},   {"ushort", ScalarType::UInt16},
        {"int32", ScalarType::Int32},     {"int", ScalarType::Int32},
        {"uint32", ScalarType::UInt32},   {"uint", ScalarType::UInt32},
        {"float32", ScalarType::Float32}, {"float", ScalarType::Float32},
        {"float64", ScalarType::Float64}, {"double", ScalarType::Float64},
    };
    for (const auto& n : names)
        if (name == n.name) {
            *out = n.type;
            return true;
        }
    return false;
}

double Volume::value(size_t x, size_t y, size_t z) const {
    if (x >= dims[0] || y >= dims[1] || z >= dims[2] || !data)
        throw Error(source + ": sample (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                    std::to_string(z) + ") is outside the volume.");
    const size_t i = x + dims[0] * (y + dims[1] * z);
    switch (type) {
        case ScalarType::Int8: return as<int8_t>()[i];
        case ScalarType::UInt8: return as<uint8_t>()[i];
        case ScalarType::Int16: return as<int16_t>()[i];
        case ScalarType::UInt16: return as<uint16_t>()[i];
        case ScalarType::Int32: return as<int32_t>()[i];
        case ScalarType::UInt32: return as<uint32_t>()[i];
        case ScalarType::Float32: return as<float>()[i];
        case ScalarType::Float64: return as<double>()[i];
    }
    return 0;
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
    switch (v.type) {
        case ScalarType::Int8: return typedRange(v.as<int8_t>(), n, lo, hi);
        case ScalarType::UInt8: return typedRange(v.as<uint8_t>(), n, lo, hi);
        case ScalarType::Int16: return typedRange(v.as<int16_t>(), n, lo, hi);
        case ScalarType::UInt16: return typedRange(v.as<uint16_t>(), n, lo, hi);
        case ScalarType::Int32: return typedRange(v.as<int32_t>(), n, lo, hi);
        case ScalarType::UInt32: return typedRange(v.as<uint32_t>(), n, lo, hi);
        case ScalarType::Float32: return typedRange(v.as<float>(), n, lo, hi);
        case ScalarType::Float64: return typedRange(v.as<double>(), n, lo, hi);
    }
    return false;
}

Volume loadRaw(const std::string& path, const VolumeLoadOptions& options) {
    if (!options.have_raw_layout)
        volume_detail::fail(path, "not a NRRD (.nhdr, .nrrd), NIfTI-1 (.nii, .nii.gz), NumPy (.npy) or "
                                  "HDF5 (FILE.h5:/dataset) name, nor a DICOM file or series folder, and no raw "
                                  "layout (dims, type, spacing) was given for a headerless file.");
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

namespace {

bool endsWith(const std::string& s, const char* suffix) {
    const size_t n = std::strlen(suffix);
    if (s.size() < n) return false;
    for (size_t i = 0; i < n; ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
    return true;
}

}  // namespace

Volume loadVolume(const std::string& path, const VolumeLoadOptions& options) {
    std::string h5_file, h5_dataset;
    if (splitHdf5Spec(path, &h5_file, &h5_dataset)) return loadHdf5(h5_file, h5_dataset, options);
    if (endsWith(path, ".nhdr") || endsWith(path, ".nrrd")) return loadNrrd(path, options);
    if (endsWith(path, ".nii") || endsWith(path, ".nii.gz")) return loadNifti(path, options);
    if (endsWith(path, ".npy")) return loadNpy(path, options);
    if (!options.have_raw_layout && looksLikeDicom(path)) {
        struct stat st {};
        const bool folder = ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
        Volume v = loadDicomSeries(folder ? dicomFolderFiles(path) : std::vector<std::string>{path}, options);
        v.source = path;
        return v;
    }
    return loadRaw(path, options);
}

}  // namespace isoplane
