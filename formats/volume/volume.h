// SPDX-License-Identifier: BSD-3-Clause
// Volumes as isoplane reads them: a regular grid of scalars, x fastest (index = x + X*(y + Y*z)),
// held in the file's own scalar type, native-endian, either memory-mapped or in memory.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "formats/volume/scalar_type.h"

namespace isoplane {

// Where a file placed its samples in its world frame, and what the reader made of it
// (SPEC.md, "Orientation"). The readers turn every axis-aligned placement into the renderer's
// frame: index axis a of the Volume increases along world axis a, so the image shows the world
// frame (RAS for patient data) whatever the order and sense of the file's axes.
struct VolumeOrientation {
    // Where the placement came from: "sform", "qform", "space directions", "spacings",
    // "ImagePositionPatient", or "none" (the file places nothing: index space is shown).
    std::string source = "none";
    // The world frame of Volume's axes: "RAS" (patient: +x right, +y anterior, +z superior;
    // NIfTI's frame, LPS files are turned into it), a NRRD 'space' that is not a patient frame
    // ("scanner-xyz", "3D-right-handed", "3D-left-handed"), or "" (no frame declared).
    std::string frame;
    // The world direction along which each of the file's index axes i, j, k increases, as the
    // file stored them: "RAS" (the file is in Volume's order), "LAS" (i runs right to left: the
    // samples were mirrored in x at load), "-x+y+z" in a frame without anatomical names, ...
    std::string file_axes;
    bool reoriented = false;                   // the samples were permuted or flipped (a copy)
    std::array<double, 3> origin{0, 0, 0};     // world position of Volume's sample (0, 0, 0)
};

struct Volume {
    std::array<size_t, 3> dims{0, 0, 0};           // X, Y, Z samples
    std::array<double, 3> spacing{1.0, 1.0, 1.0};  // world distance between samples per axis
    ScalarType type = ScalarType::UInt8;
    const void* data = nullptr;                    // dims[0]*dims[1]*dims[2] samples
    std::shared_ptr<const void> owner;             // keeps the mapping or buffer alive
    bool mapped = false;                           // data points into a read-only file mapping
    std::string source;                            // file path, or the built-in's name
    // Physical value = stored * value_scale + value_offset (NIfTI scl_slope/scl_inter, DICOM
    // RescaleSlope/RescaleIntercept). The samples stay as stored, so that a mapped file needs no
    // copy and an integer volume stays integer; isovalues and windows given in physical units are
    // mapped to stored units once (storedValue), which is exact for integer samples. value_scale
    // is always > 0: a reader that meets a negative slope reflects the samples at load (SPEC.md),
    // so "inside" (stored > stored isovalue) means physical > physical isovalue for every reader.
    double value_scale = 1.0;
    double value_offset = 0.0;
    VolumeOrientation orientation;

    // Physical units <-> stored units; the identity (bit for bit) when the volume is not scaled.
    double physicalValue(double stored) const {
        return value_scale == 1.0 && value_offset == 0.0 ? stored : stored * value_scale + value_offset;
    }
    double storedValue(double physical) const {
        return value_scale == 1.0 && value_offset == 0.0 ? physical : (physical - value_offset) / value_scale;
    }
    bool scaled() const { return !(value_scale == 1.0 && value_offset == 0.0); }

    size_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
    size_t byteCount() const { return voxelCount() * scalarSize(type); }
    // The sample at (x, y, z) as a double; for tests and slow paths only.
    double value(size_t x, size_t y, size_t z) const;
    template <class T> const T* as() const { return static_cast<const T*>(data); }
};

// The smallest and largest sample, NaN samples left out (the renderers count them as outside
// the surface). Returns false, leaving *lo and *hi alone, when the volume holds no sample that is
// not NaN: such a volume has no isosurface at any isovalue. One pass over the samples.
bool sampleRange(const Volume& volume, double* lo, double* hi);

// Options for a headerless raw file (and overrides for the other readers).
struct RawLayout {
    std::array<size_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    ScalarType type = ScalarType::UInt8;
    bool big_endian = false;
    uint64_t header_bytes = 0;  // bytes to skip before the samples
};

struct VolumeLoadOptions {
    bool have_raw_layout = false;  // required for a headerless raw file
    RawLayout raw;
    // Map raw little-endian data instead of copying it. A mapped file that shrinks while in use
    // raises SIGBUS on the next read past its new end (runtime/mapped_files.h: the tools turn it
    // into a message and exit status 1); false is the safe mode that copies the samples.
    bool allow_mmap = true;
    // Read an HDF5 file in a child process first: libhdf5 crashes (SIGSEGV, heap overflows) on
    // some malformed files (docs/design/hostile-inputs.md), and a crash there then becomes an Error naming
    // the file instead of killing the caller. The child is the program isoplane-hdf5-check, started
    // by posix_spawn (safe from any thread) and found in $ISOPLANE_LIBEXEC, beside the program or
    // module that holds the reader, or in the build's and the install's folders of programs; a
    // missing helper is an Error. A child still running after hdf5_check_seconds is killed and
    // the file refused.
    bool isolate_hdf5 = true;
    double hdf5_check_seconds = 600;
};

// Reads a volume, choosing the reader from the name: *.nhdr / *.nrrd (NRRD), *.nii / *.nii.gz
// (NIfTI-1), *.npy (NumPy), FILE.h5:/path/to/dataset (HDF5), a folder or a file starting like a
// DICOM file (a DICOM series, formats/volume/dicom.h), anything else with options.have_raw_layout (raw).
// Throws isoplane::Error naming the file and the field on any problem; never reads past a buffer.
Volume loadVolume(const std::string& path, const VolumeLoadOptions& options = {});

// The files loadVolume(spec) or loadVolumeOrBuiltin(spec) reads, for a tool to check that it will
// not write over them: the file itself; FILE.h5 of FILE.h5:/dataset; with a NRRD header naming a
// 'data file', that file too (found as the reader finds it); none for builtin:. A header that
// cannot be read or parsed gives itself alone (loading it says what is wrong). Reads at most the
// first MiB of a NRRD header, and only of a regular file (it never waits on a FIFO); never throws.
std::vector<std::string> volumeFiles(const std::string& spec);

}  // namespace isoplane
