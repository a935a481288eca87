// SPDX-License-Identifier: BSD-3-Clause
// The volume format rows (formats/volume/registry.h) and the loaders that dispatch through them.
#include "formats/volume/registry.h"

#include <sys/stat.h>

#include <cctype>
#include <cstring>

#include "formats/volume/builtin.h"
#include "formats/volume/dicom.h"
#include "formats/volume/npy.h"
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

bool endsWithNoCase(const std::string& s, const char* suffix) {
    const size_t n = std::strlen(suffix);
    if (s.size() < n) return false;
    for (size_t i = 0; i < n; ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != suffix[i]) return false;
    return true;
}

bool isBuiltinSpec(const std::string& spec, const VolumeLoadOptions&) { return spec.rfind("builtin:", 0) == 0; }

Volume loadBuiltin(const std::string& spec, const VolumeLoadOptions&) {
    std::string name;
    size_t n = 0;
    parseBuiltinSpec(spec, &name, &n);
    return name == "sphere" ? makeSphereVolume(n) : makeMarschnerLobbVolume(n);
}

// The sphere builds only the planes asked for; the other built-ins are built whole.
VolumeSlab loadBuiltinSlab(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose) {
    std::string name;
    size_t n = 0;
    parseBuiltinSpec(spec, &name, &n);
    if (name != "sphere") return volumeSlabOfWhole(spec, options, choose);
    VolumeSlab out;
    out.full_dims = {n, n, n};
    const std::array<size_t, 2> r = checkedSlabRange(spec, choose, out.full_dims);
    out.volume = makeSphereSlab(n, r[0], r[1]);
    out.z_first = r[0];
    out.access = "generated";
    return out;
}

std::vector<std::string> noFiles(const std::string&) { return {}; }

bool isHdf5Spec(const std::string& spec, const VolumeLoadOptions&) {
    std::string file, dataset;
    return splitHdf5Spec(spec, &file, &dataset);
}

Volume loadHdf5Spec(const std::string& spec, const VolumeLoadOptions& options) {
    std::string file, dataset;
    splitHdf5Spec(spec, &file, &dataset);
    return loadHdf5(file, dataset, options);
}

VolumeSlab loadHdf5SpecSlab(const std::string& spec, const VolumeLoadOptions&, const ZRangeChooser& choose) {
    std::string file, dataset;
    splitHdf5Spec(spec, &file, &dataset);
    VolumeSlab out;
    out.volume = loadHdf5Slab(file, dataset, choose, &out.full_dims, &out.z_first);
    out.access = "hyperslab";
    return out;
}

std::vector<std::string> hdf5Files(const std::string& spec) {
    std::string file, dataset;
    splitHdf5Spec(spec, &file, &dataset);
    return {file};
}

bool isNrrdName(const std::string& spec, const VolumeLoadOptions&) {
    return endsWithNoCase(spec, ".nhdr") || endsWithNoCase(spec, ".nrrd");
}
bool isNiftiName(const std::string& spec, const VolumeLoadOptions&) {
    return endsWithNoCase(spec, ".nii") || endsWithNoCase(spec, ".nii.gz");
}
bool isNpyName(const std::string& spec, const VolumeLoadOptions&) { return endsWithNoCase(spec, ".npy"); }

// A raw layout given on the command line wins over a file that merely starts like DICOM.
bool isDicomSpec(const std::string& spec, const VolumeLoadOptions& options) {
    return !options.have_raw_layout && looksLikeDicom(spec);
}

Volume loadDicomSpec(const std::string& spec, const VolumeLoadOptions& options) {
    struct stat st {};
    const bool folder = ::stat(spec.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    Volume v = loadDicomSeries(folder ? dicomFolderFiles(spec) : std::vector<std::string>{spec}, options);
    v.source = spec;
    return v;
}

bool anySpec(const std::string&, const VolumeLoadOptions&) { return true; }

}  // namespace

const std::vector<VolumeFormat>& volumeFormats() {
    static const std::vector<VolumeFormat> rows = {
        {"built-in", "builtin:sphere[:N] / builtin:marschner-lobb[:N]", isBuiltinSpec, loadBuiltin, loadBuiltinSlab,
         noFiles, true},
        {"HDF5", "FILE.h5:/dataset", isHdf5Spec, loadHdf5Spec, loadHdf5SpecSlab, hdf5Files, false},
        {"NRRD", ".nhdr/.nrrd", isNrrdName, loadNrrd, nullptr, nrrdFiles, false},
        {"NIfTI-1", ".nii/.nii.gz", isNiftiName, loadNifti, nullptr, nullptr, false},
        {"NumPy", ".npy", isNpyName, loadNpy, nullptr, nullptr, false},
        {"DICOM", "a DICOM series folder or file", isDicomSpec, loadDicomSpec, nullptr, nullptr, false},
        {"raw", "a headerless raw file with --raw-*", anySpec, loadRaw, nullptr, nullptr, false},
    };
    return rows;
}

const VolumeFormat& volumeFormatOf(const std::string& spec, const VolumeLoadOptions& options, bool include_built_in) {
    for (const VolumeFormat& f : volumeFormats())
        if ((include_built_in || !f.built_in) && f.detects(spec, options)) return f;
    return volumeFormats().back();
}

std::string volumeFormatsHelp(size_t first_column, size_t width, const std::string& indent) {
    std::vector<std::string> items;
    for (const VolumeFormat& f : volumeFormats())
        if (!f.built_in) items.push_back(f.help);
    for (const VolumeFormat& f : volumeFormats())
        if (f.built_in) items.push_back(std::string("or ") + f.help);
    std::string out;
    size_t column = first_column;
    for (size_t i = 0; i < items.size(); ++i) {
        const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
        const bool first = i == 0;
        if (!first && width && column + 1 + item.size() > width) {
            out += '\n' + indent;
            column = indent.size();
        } else if (!first) {
            out += ' ';
            ++column;
        }
        out += item;
        column += item.size();
    }
    return out;
}

}  // namespace isoplane
