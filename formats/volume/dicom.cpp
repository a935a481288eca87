// SPDX-License-Identifier: BSD-3-Clause
// DICOM series: each slice's decoded pixels, position, orientation, pixel spacing and rescale from
// GDCM (gdcm::ImageReader, in the module of dicom_slice.h, loaded on the first DICOM file); the
// geometry checks and the assembly are isoplane's.
#include "formats/volume/dicom.h"

#include "formats/volume/dicom_slice.h"
#include "formats/volume/orientation.h"
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>

namespace isoplane {

using volume_detail::fail;

bool dicomSupported() { return ISOPLANE_HAVE_GDCM != 0; }

bool looksLikeDicom(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return false;
    if (S_ISDIR(st.st_mode)) return true;
    if (!S_ISREG(st.st_mode)) return false;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    char head[132];
    const size_t got = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    return got == sizeof head && std::memcmp(head + 128, "DICM", 4) == 0;
}

std::vector<std::string> dicomFolderFiles(const std::string& folder) {
    std::unique_ptr<DIR, int (*)(DIR*)> dir(::opendir(folder.c_str()), ::closedir);
    if (!dir) fail(folder, std::string("cannot read the folder: ") + std::strerror(errno) + ".");
    std::vector<std::string> files;
    const std::string prefix = folder.empty() || folder.back() == '/' ? folder : folder + "/";
    while (const dirent* e = ::readdir(dir.get())) {
        std::string name = e->d_name, upper = name;
        for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
        if (name.empty() || name[0] == '.' || upper == "DICOMDIR") continue;
        struct stat st {};
        if (::stat((prefix + name).c_str(), &st) == 0 && S_ISREG(st.st_mode)) files.push_back(prefix + name);
    }
    if (files.empty()) fail(folder, "the folder holds no files; a DICOM series folder holds the series' slice files.");
    std::sort(files.begin(), files.end());
    return files;
}

#if ISOPLANE_HAVE_GDCM

namespace {

using Vec3 = std::array<double, 3>;

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::string mm(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.6g mm", v);
    return s;
}

struct Slice : DicomSliceFacts {
    std::string file;
    double along = 0;  // position along the slice normal
};

// GDCM's module, loaded once per process from the first folder of helperFolders() that holds it.
DicomReadSlice dicomModule(const std::string& file) {
    static std::once_flag once;
    static DicomReadSlice entry = nullptr;
    static std::string looked;
    std::call_once(once, [] {
        for (const std::string& folder : helperFolders()) {
            const std::string path = folder + "/" + kDicomModule;
            struct stat st {};
            if (::stat(path.c_str(), &st) != 0) {
                looked += (looked.empty() ? "" : ", ") + folder;
                continue;
            }
            // Never closed: GDCM builds its dictionaries once per process.
            void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (handle) entry = reinterpret_cast<DicomReadSlice>(::dlsym(handle, kDicomModuleEntry));
            if (entry) return;
            const char* why = ::dlerror();
            looked += (looked.empty() ? "" : ", ") + path + " (" + (why ? why : "no entry point") + ")";
        }
    });
    if (!entry)
        fail(file, std::string("cannot read DICOM: GDCM's reader module '") + kDicomModule + "' loads from none of " +
                       looked + " (set ISOPLANE_LIBEXEC to the folder of the tools).");
    return entry;
}

Slice readSlice(const std::string& file) {
    Slice s;
    s.file = file;
    std::string problem;
    if (!dicomModule(file)(file.c_str(), &s, &problem)) fail(file, "GDCM failed reading it: " + problem + ".");
    using Stop = DicomSliceFacts::Stop;
    switch (s.stop) {
        case Stop::Unreadable: fail(file, "GDCM cannot read it as a DICOM image.");
        case Stop::NoSeriesUid: fail(file, "has no SeriesInstanceUID (0020,000E).");
        case Stop::NoPlacement:
            fail(file, "has no ImagePositionPatient (0020,0032) or ImageOrientationPatient (0020,0037), so the slice "
                       "cannot be placed in the series.");
        case Stop::MultiFrame: fail(file, "is a multi-frame image; isoplane reads series of single-frame slices.");
        case Stop::SamplesPerPixel:
            fail(file, "has " + std::to_string(s.samples_per_pixel) + " samples per pixel; isoplane reads grey images.");
        case Stop::PixelType: fail(file, "has pixels of type " + s.gdcm_type + ", which isoplane does not read.");
        case Stop::None:
        case Stop::Undecodable: break;
    }
    if (!(s.slope != 0) || !std::isfinite(s.slope) || !std::isfinite(s.intercept))
        fail(file, "RescaleSlope " + std::to_string(s.slope) + " / RescaleIntercept " + std::to_string(s.intercept) +
                       " do not scale the values (the slope must be a finite non-zero number).");
    const uint64_t bytes = uint64_t(s.cols) * s.rows * scalarSize(s.type);
    if (s.buffer_bytes != bytes || s.stop == Stop::Undecodable)
        fail(file, "GDCM cannot decode its pixel data (" + std::to_string(s.buffer_bytes) + " bytes for " +
                       std::to_string(s.cols) + " x " + std::to_string(s.rows) + " " + scalarTypeName(s.type) + ").");
    return s;
}

bool near(const Vec3& a, const Vec3& b, double tol) {
    for (int k = 0; k < 3; ++k)
        if (std::fabs(a[k] - b[k]) > tol) return false;
    return true;
}

// Every slice agrees with the first on what makes them one volume.
void checkConsistent(const std::vector<Slice>& slices) {
    const Slice& f = slices[0];
    for (const Slice& s : slices) {
        const std::string versus = " differs from " + f.file + "'s";
        if (s.series_uid != f.series_uid)
            fail(s.file, "its SeriesInstanceUID " + s.series_uid + versus + " (" + f.series_uid +
                             "): the files mix several series.");
        if (s.cols != f.cols || s.rows != f.rows)
            fail(s.file, "its size " + std::to_string(s.cols) + " x " + std::to_string(s.rows) + versus + " (" +
                             std::to_string(f.cols) + " x " + std::to_string(f.rows) + ").");
        if (s.type != f.type)
            fail(s.file, std::string("its pixel type ") + scalarTypeName(s.type) + versus + " (" + scalarTypeName(f.type) + ").");
        if (!near(s.row_dir, f.row_dir, 1e-4) || !near(s.col_dir, f.col_dir, 1e-4))
            fail(s.file, "its ImageOrientationPatient" + versus + ".");
        if (std::fabs(s.spacing_i - f.spacing_i) > 1e-4 * f.spacing_i || std::fabs(s.spacing_j - f.spacing_j) > 1e-4 * f.spacing_j)
            fail(s.file, "its PixelSpacing" + versus + ".");
        if (s.slope != f.slope || s.intercept != f.intercept)
            fail(s.file, "its RescaleSlope/RescaleIntercept" + versus + "; isoplane reads series with one rescale.");
    }
    if (std::fabs(dot(f.row_dir, f.col_dir)) > 1e-3 || std::fabs(dot(f.row_dir, f.row_dir) - 1) > 1e-3 ||
        std::fabs(dot(f.col_dir, f.col_dir) - 1) > 1e-3)
        fail(f.file, "its ImageOrientationPatient's row and column directions are not orthogonal unit vectors.");
}

// Sorts the slices along the normal and returns the mean slice step; refuses duplicates, gaps and
// tilts.
// Positions are decimal strings, often with 3 decimals, so neighbours may differ from the step by
// rounding: 1 % of the step is allowed (a missing slice is 100 %), and a slice may lie off the
// normal by 0.1 % of its distance plus 1 % of the step (a gantry tilt of 5 degrees is 8.7 %).
double orderSlices(std::vector<Slice>& slices, const Vec3& normal) {
    for (Slice& s : slices) s.along = dot(s.position, normal);
    std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });
    if (slices.size() == 1) return 1.0;
    double step = HUGE_VAL;
    for (size_t k = 1; k < slices.size(); ++k) {
        const double d = slices[k].along - slices[k - 1].along;
        if (!(d > 1e-6))
            fail(slices[k].file, "lies at the same position along the slice normal as " + slices[k - 1].file +
                                     ": the files hold a slice twice, or several series.");
        step = std::min(step, d);
    }
    for (size_t k = 1; k < slices.size(); ++k) {
        const double d = slices[k].along - slices[k - 1].along;
        if (d > step * 1.01)
            fail(slices[k].file, "is " + mm(d) + " from the slice before it (" + slices[k - 1].file +
                                     ") where the series' slices are " + mm(step) +
                                     " apart: a slice is missing or the spacing is uneven.");
    }
    const Vec3& p0 = slices[0].position;
    for (const Slice& s : slices) {
        Vec3 off{s.position[0] - p0[0], s.position[1] - p0[1], s.position[2] - p0[2]};
        const double a = dot(off, normal);
        const double perp = std::sqrt(std::max(0.0, dot(off, off) - a * a));
        if (perp > 1e-3 * std::fabs(a) + 1e-2 * step)
            fail(s.file, "its ImagePositionPatient is " + mm(perp) + " off the slice normal through " + slices[0].file +
                             ": the series has a gantry tilt (its slices do not stack along their normal); "
                             "isoplane refuses tilted series rather than render them sheared.");
    }
    // The mean step: rounding errors of the positions average out.
    return (slices.back().along - slices.front().along) / double(slices.size() - 1);
}

}  // namespace

Volume loadDicomSeries(const std::vector<std::string>& files, const VolumeLoadOptions&) {
    if (files.empty()) throw Error("A DICOM series needs at least one slice file.");
    std::vector<Slice> slices;
    slices.reserve(files.size());
    for (const std::string& f : files) slices.push_back(readSlice(f));
    checkConsistent(slices);
    const Vec3 normal = cross(slices[0].row_dir, slices[0].col_dir);
    const double step = orderSlices(slices, normal);

    Volume v;
    v.source = files.size() == 1 ? files[0] : files[0].substr(0, files[0].find_last_of('/') + 1);
    if (v.source.empty()) v.source = files[0];
    v.dims = {slices[0].cols, slices[0].rows, slices.size()};
    v.type = slices[0].type;
    const uint64_t bytes = volume_detail::checkedByteCount(v.dims, v.type, v.source, "Rows/Columns");
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(bytes, v.source);
    const size_t plane = slices[0].pixels.size();
    for (size_t k = 0; k < slices.size(); ++k) {
        std::memcpy(buffer.get() + k * plane, slices[k].pixels.data(), plane);
        std::vector<char>().swap(slices[k].pixels);
    }
    v.data = buffer.get();
    v.owner = buffer;

    // DICOM's patient frame is LPS; Volume's is RAS: x and y change sign.
    volume_detail::Placement p;
    const Slice& f = slices[0];
    const double sign[3] = {-1, -1, 1};
    for (int w = 0; w < 3; ++w) {
        p.axes[w][0] = sign[w] * f.row_dir[w] * f.spacing_i;
        p.axes[w][1] = sign[w] * f.col_dir[w] * f.spacing_j;
        p.axes[w][2] = sign[w] * normal[w] * step;
        p.origin[w] = sign[w] * f.position[w];
    }
    p.source = "ImagePositionPatient";
    p.frame = "RAS";
    volume_detail::placeVolume(&v, p, "ImageOrientationPatient");
    if (f.slope != 1.0 || f.intercept != 0.0) volume_detail::applyValueScaling(&v, f.slope, f.intercept);
    return v;
}

#else

Volume loadDicomSeries(const std::vector<std::string>& files, const VolumeLoadOptions&) {
    fail(files.empty() ? std::string("DICOM series") : files[0],
         "this is a DICOM series, and this isoplane was built without GDCM (Debian: libgdcm-dev), which reads DICOM.");
}

#endif

}  // namespace isoplane
