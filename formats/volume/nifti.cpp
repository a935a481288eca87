// SPDX-License-Identifier: BSD-3-Clause
// NIfTI-1 header and data, after the NIfTI-1 definition (nifti1.h, NIfTI DFWG 2004): the fields
// that place, type and scale the samples are read; the qform/sform placement is applied at load
// (orientation.h) so that the renderer, which works in index space, shows the RAS world.
#include "formats/volume/nifti.h"

#include "formats/volume/sample_io.h"
#include "runtime/regular_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace isoplane {

using volume_detail::fail;

namespace {

struct Fields {
    const uint8_t* p;
    bool swap;
    // The field of type T at byte offset `at`, in the machine's byte order.
    template <class T>
    T get(size_t at) const {
        T r;
        std::memcpy(&r, p + at, sizeof r);
        if (swap) volume_detail::byteSwapSamples(&r, 1, sizeof r);
        return r;
    }
    int32_t i32(size_t at) const { return get<int32_t>(at); }
    int16_t i16(size_t at) const { return get<int16_t>(at); }
    float f32(size_t at) const { return get<float>(at); }
};

// Byte offsets of the NIfTI-1 fields used here.
constexpr size_t kSizeofHdr = 0, kDim = 40, kDatatype = 70, kBitpix = 72, kPixdim = 76,
                 kVoxOffset = 108, kSclSlope = 112, kSclInter = 116, kQformCode = 252, kSformCode = 254,
                 kQuaternB = 256, kQoffsetX = 268, kSrowX = 280, kMagic = 344;

bool datatypeOf(int code, ScalarType* out) {
    switch (code) {
        case 2: *out = ScalarType::UInt8; return true;      // DT_UINT8
        case 4: *out = ScalarType::Int16; return true;      // DT_INT16
        case 8: *out = ScalarType::Int32; return true;      // DT_INT32
        case 16: *out = ScalarType::Float32; return true;   // DT_FLOAT32
        case 64: *out = ScalarType::Float64; return true;   // DT_FLOAT64
        case 256: *out = ScalarType::Int8; return true;     // DT_INT8
        case 512: *out = ScalarType::UInt16; return true;   // DT_UINT16
        case 768: *out = ScalarType::UInt32; return true;   // DT_UINT32
        default: return false;
    }
}

// The qform's matrix, as nifti1.h defines it: R(quaternion b, c, d) * diag(dx, dy, qfac * dz),
// with a = sqrt(1 - b^2 - c^2 - d^2) (b, c, d renormalised when that is not positive).
volume_detail::AxisMatrix qformAxes(const Fields& f, const std::array<double, 3>& spacing) {
    double b = f.f32(kQuaternB), c = f.f32(kQuaternB + 4), d = f.f32(kQuaternB + 8);
    double a = 1.0 - (b * b + c * c + d * d);
    if (a < 1e-7) {
        const double n = std::sqrt(b * b + c * c + d * d);
        a = 0, b /= n, c /= n, d /= n;
    } else {
        a = std::sqrt(a);
    }
    const double qfac = f.f32(kPixdim) < 0 ? -1.0 : 1.0;
    const double r[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                            {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                            {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
    const double scale[3] = {spacing[0], spacing[1], qfac * spacing[2]};
    volume_detail::AxisMatrix m;
    for (int w = 0; w < 3; ++w)
        for (int k = 0; k < 3; ++k) m[w][k] = r[w][k] * scale[k];
    return m;
}

// sform when sform_code > 0, else qform when qform_code > 0 (NIfTI's preference for the
// "aligned" over the "scanner" transform), else none.
void readPlacement(const Fields& f, NiftiHeader* h, const std::string& file) {
    h->qform_code = f.i16(kQformCode);
    h->sform_code = f.i16(kSformCode);
    volume_detail::Placement& p = h->placement;
    if (h->sform_code > 0) {
        for (int w = 0; w < 3; ++w) {
            for (int k = 0; k < 3; ++k) p.axes[w][k] = f.f32(kSrowX + 16 * w + 4 * k);
            p.origin[w] = f.f32(kSrowX + 16 * w + 12);
        }
        p.source = "sform";
    } else if (h->qform_code > 0) {
        p.axes = qformAxes(f, h->spacing);
        for (int w = 0; w < 3; ++w) p.origin[w] = f.f32(kQoffsetX + 4 * w);
        p.source = "qform";
    } else {
        return;
    }
    p.frame = "RAS";
    for (double o : p.origin)
        if (!std::isfinite(o))
            fail(file, "field '" + std::string(p.source == "sform" ? "srow" : "qoffset") + "' gives a non-finite origin.");
}

}  // namespace

NiftiHeader parseNiftiHeader(const uint8_t* bytes, size_t size, const std::string& file) {
    if (size < kNiftiHeaderBytes)
        fail(file, "the file holds " + std::to_string(size) +
                       " bytes, fewer than the 348-byte NIfTI-1 header (field 'sizeof_hdr').");
    NiftiHeader h;
    Fields f{bytes, false};
    int32_t sizeof_hdr = f.i32(kSizeofHdr);
    if (sizeof_hdr != 348) {
        f.swap = true;
        if (f.i32(kSizeofHdr) == 348) {
            h.big_endian = !volume_detail::hostIsBigEndian();
        } else {
            if (sizeof_hdr == 540 || f.i32(kSizeofHdr) == 540)
                fail(file, "field 'sizeof_hdr' is 540: this is a NIfTI-2 file, and isoplane reads NIfTI-1.");
            fail(file, "field 'sizeof_hdr' is " + std::to_string(sizeof_hdr) +
                           ", expected 348 (not a NIfTI-1 file).");
        }
    } else {
        h.big_endian = volume_detail::hostIsBigEndian();
    }

    const uint8_t* magic = bytes + kMagic;
    if (std::memcmp(magic, "ni1\0", 4) == 0)
        fail(file, "field 'magic' is 'ni1': a header/image pair; isoplane reads single-file "
                   "NIfTI-1 ('n+1') only.");
    if (std::memcmp(magic, "n+1\0", 4) != 0)
        fail(file, "field 'magic' is not 'n+1' (an Analyze 7.5 file, or not NIfTI-1).");

    const int dim0 = f.i16(kDim);
    if (dim0 < 3 || dim0 > 7)
        fail(file, "field 'dim[0]' is " + std::to_string(dim0) + "; isoplane reads 3-D volumes.");
    for (int a = 4; a <= dim0; ++a)
        if (f.i16(kDim + 2 * a) != 1)
            fail(file, "field 'dim[" + std::to_string(a) + "]' is " +
                           std::to_string(f.i16(kDim + 2 * a)) +
                           "; isoplane reads one 3-D scalar volume, so axes past the third must "
                           "have size 1.");
    for (int a = 0; a < 3; ++a) {
        const int d = f.i16(kDim + 2 * (a + 1));
        if (d < 1)
            fail(file, "field 'dim[" + std::to_string(a + 1) + "]' is " + std::to_string(d) +
                           "; every axis needs at least 1 sample.");
        h.dims[a] = size_t(d);
    }

    const int datatype = f.i16(kDatatype);
    if (!datatypeOf(datatype, &h.type))
        fail(file, "field 'datatype' is " + std::to_string(datatype) +
                       ", which isoplane does not read (it reads codes 2, 4, 8, 16, 64, 256, 512, 768).");
    const int bitpix = f.i16(kBitpix);
    if (bitpix != int(8 * scalarSize(h.type)))
        fail(file, "field 'bitpix' is " + std::to_string(bitpix) + " but datatype " +
                       std::to_string(datatype) + " has " + std::to_string(8 * scalarSize(h.type)) +
                       "-bit samples.");

    for (int a = 0; a < 3; ++a) {
        const float s = f.f32(kPixdim + 4 * (a + 1));
        if (!std::isfinite(s) || s == 0.0f)
            fail(file, "field 'pixdim[" + std::to_string(a + 1) + "]' is " + std::to_string(s) +
                           "; isoplane needs a finite non-zero spacing on every axis.");
        h.spacing[a] = std::fabs(double(s));
    }

    const float vox = f.f32(kVoxOffset);
    if (!std::isfinite(vox) || vox < float(kNiftiHeaderBytes) || vox != std::floor(vox) ||
        double(vox) > double(volume_detail::kMaxVolumeBytes))
        fail(file, "field 'vox_offset' is " + std::to_string(vox) +
                       "; it must be a whole number of bytes, at least 348.");
    h.vox_offset = uint64_t(vox);

    // NIfTI: a slope of 0 means the values are not scaled.
    const float slope = f.f32(kSclSlope), inter = f.f32(kSclInter);
    if (std::isfinite(slope) && slope != 0.0f) {
        h.scl_slope = slope;
        h.scl_inter = std::isfinite(inter) ? inter : 0.0;
    }
    readPlacement(f, &h, file);
    volume_detail::checkedByteCount(h.dims, h.type, file, "dim");
    return h;
}

Volume loadNifti(const std::string& path, const VolumeLoadOptions& options) {
    // gzopen reads plain files transparently, so one path reads both .nii and .nii.gz headers.
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) fail(path, problem + ".");
    volume_detail::GzFile gz(gzdopen(fd, "rb"));
    if (!gz) {
        ::close(fd);
        fail(path, std::string("cannot open: ") + std::strerror(errno) + ".");
    }
    uint8_t bytes[kNiftiHeaderBytes];
    const uint64_t got = volume_detail::gzReadFully(gz.get(), bytes, sizeof bytes, path, path);
    const bool compressed = !gzdirect(gz.get());
    gz.reset();
    const NiftiHeader h = parseNiftiHeader(bytes, size_t(got), path);

    Volume v;
    v.dims = h.dims;
    v.spacing = h.spacing;
    v.type = h.type;
    v.source = path;

    volume_detail::SampleSource src;
    src.path = path;
    src.named_as = path;
    src.gzip = compressed;
    src.byte_skip = h.vox_offset;
    src.big_endian = h.big_endian;
    src.offset_field = "vox_offset";
    src.dims_field = "dim";
    volume_detail::readSamples(src, options, &v);
    if (h.scl_slope != 1.0 || h.scl_inter != 0.0) volume_detail::applyValueScaling(&v, h.scl_slope, h.scl_inter);
    if (h.placement.source != "none")
        volume_detail::placeVolume(&v, h.placement, h.placement.source == "sform" ? "srow_x/y/z" : "quatern_b/c/d");
    return v;
}

}  // namespace isoplane
