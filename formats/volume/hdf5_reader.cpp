// HDF5 datasets through the HDF5 C library (1.10 API).
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "formats/hdf5_extent.h"

#include <hdf5.h>

#include <cctype>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>
#include <sys/wait.h>
#include <unistd.h>

namespace isoplane {

using volume_detail::fail;

bool splitHdf5Spec(const std::string& spec, std::string* file, std::string* dataset) {
    std::string lower = spec;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const char* ext : {".h5:", ".hdf5:", ".he5:"}) {
        const size_t at = lower.rfind(ext);
        if (at == std::string::npos) continue;
        const size_t colon = at + std::string(ext).size() - 1;
        *file = spec.substr(0, colon);
        *dataset = spec.substr(colon + 1);
        return true;
    }
    return false;
}

namespace {

// Closes an HDF5 id with the right function when it goes out of scope.
struct Id {
    hid_t id;
    herr_t (*close)(hid_t);
    ~Id() {
        if (id >= 0) close(id);
    }
};

// HDF5 prints its error stack to stderr by default; the message we throw says it better.
struct QuietErrors {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    QuietErrors() {
        H5Eget_auto2(H5E_DEFAULT, &func, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

bool scalarTypeOf(hid_t type, ScalarType* out, hid_t* native) {
    const H5T_class_t cls = H5Tget_class(type);
    const size_t size = H5Tget_size(type);
    if (cls == H5T_INTEGER) {
        const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
        switch (size) {
            case 1: *out = is_signed ? ScalarType::Int8 : ScalarType::UInt8;
                    *native = is_signed ? H5T_NATIVE_INT8 : H5T_NATIVE_UINT8; return true;
            case 2: *out = is_signed ? ScalarType::Int16 : ScalarType::UInt16;
                    *native = is_signed ? H5T_NATIVE_INT16 : H5T_NATIVE_UINT16; return true;
            case 4: *out = is_signed ? ScalarType::Int32 : ScalarType::UInt32;
                    *native = is_signed ? H5T_NATIVE_INT32 : H5T_NATIVE_UINT32; return true;
            default: return false;
        }
    }
    if (cls == H5T_FLOAT && size == 4) {
        *out = ScalarType::Float32;
        *native = H5T_NATIVE_FLOAT;
        return true;
    }
    if (cls == H5T_FLOAT && size == 8) {
        *out = ScalarType::Float64;
        *native = H5T_NATIVE_DOUBLE;
        return true;
    }
    return false;
}

// The HDF5 library is not built thread-safe on Debian; loads are serialised.
std::mutex& hdf5Mutex() {
    static std::mutex m;
    return m;
}

// The dataset's samples, or with choose only its z range choose(dims) (one hyperslab), *full then
// receiving the whole dataset's dims.
Volume readDataset(const std::string& file, const std::string& dataset, const VolumeLoadOptions& options,
                   const ZRangeChooser* choose, std::array<size_t, 3>* full, size_t* z_first);

}  // namespace

Volume loadHdf5(const std::string& file, const std::string& dataset, const VolumeLoadOptions& options) {
    if (options.isolate_hdf5) {
        // The same read in a child; only a death by signal matters here (an ordinary error is
        // reported by the read below, with its message).
        std::fflush(nullptr);
        const pid_t child = fork();
        if (child == 0) {
            VolumeLoadOptions inner = options;
            inner.isolate_hdf5 = false;
            inner.allow_mmap = true;
            int status = 0;
            try {
                loadHdf5(file, dataset, inner);
            } catch (...) {
                status = 1;
            }
            _exit(status);  // no atexit handlers: libhdf5's would run in the child too
        }
        if (child > 0) {
            int status = 0;
            while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
            }
            if (WIFSIGNALED(status))
                fail(file, std::string("made the HDF5 library crash while reading it (") + strsignal(WTERMSIG(status)) +
                               "): the file is malformed.");
        }
        // fork() failing (no processes left) reads in-process, as without isolation.
    }
    return readDataset(file, dataset, options, nullptr, nullptr, nullptr);
}

Volume loadHdf5Slab(const std::string& file, const std::string& dataset, const ZRangeChooser& choose,
                    std::array<size_t, 3>* full, size_t* z_first) {
    return readDataset(file, dataset, VolumeLoadOptions(), &choose, full, z_first);
}

namespace {

// H5Lexists only checks the last link, so the path is walked one group at a time.
void requireDatasetPath(hid_t f, const std::string& file, const std::string& dataset) {
    size_t at = dataset[0] == '/' ? 1 : 0;
    while (true) {
        const size_t slash = dataset.find('/', at);
        const std::string prefix = dataset.substr(0, slash);
        if (!prefix.empty() && prefix != "/" && H5Lexists(f, prefix.c_str(), H5P_DEFAULT) <= 0)
            fail(file, "has no dataset '" + dataset + "' ('" + prefix + "' does not exist).");
        if (slash == std::string::npos) break;
        at = slash + 1;
    }
}

// The dataset's attribute 'spacing' (x, y, z), when it has one, into v->spacing.
void readSpacing(hid_t d, const std::string& file, const std::string& dataset, Volume* v) {
    if (H5Aexists(d, "spacing") <= 0) return;
    Id attr{H5Aopen(d, "spacing", H5P_DEFAULT), H5Aclose};
    Id aspace{H5Aget_space(attr.id), H5Sclose};
    Id atype{H5Aget_type(attr.id), H5Tclose};
    if (H5Sget_simple_extent_npoints(aspace.id) != 3 ||
        (H5Tget_class(atype.id) != H5T_FLOAT && H5Tget_class(atype.id) != H5T_INTEGER))
        fail(file, "attribute 'spacing' of '" + dataset + "' is not 3 numbers (x, y, z).");
    double s[3];
    if (H5Aread(attr.id, H5T_NATIVE_DOUBLE, s) < 0) fail(file, "cannot read attribute 'spacing' of '" + dataset + "'.");
    for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(s[a]) || s[a] == 0)
            fail(file, "attribute 'spacing' of '" + dataset + "' has a zero or non-finite value.");
        v->spacing[a] = std::fabs(s[a]);
    }
}

// An open dataset of rank 3 and a type isoplane reads.
struct Dataset {
    hid_t id, space, native;
    hsize_t dims[3];  // slowest axis (z) first, as HDF5 orders them
};

// Only the planes z0 <= z < z1 of choose(v->dims): a hyperslab of the file's dataspace.
void readPlanes(const Dataset& d, const std::string& file, const std::string& dataset, const ZRangeChooser& choose,
                std::array<size_t, 3>* full, size_t* z_first, Volume* v) {
    *full = v->dims;
    const std::array<size_t, 2> range = choose(v->dims);
    if (!(range[0] < range[1] && range[1] <= v->dims[2]))
        fail(file, "dataset '" + dataset + "': the z range to read lies outside its " + std::to_string(v->dims[2]) +
                       " planes.");
    *z_first = range[0];
    v->dims[2] = range[1] - range[0];
    const hsize_t start[3] = {hsize_t(range[0]), 0, 0}, count[3] = {hsize_t(v->dims[2]), d.dims[1], d.dims[2]};
    if (H5Sselect_hyperslab(d.space, H5S_SELECT_SET, start, nullptr, count, nullptr) < 0)
        fail(file, "cannot select planes of dataset '" + dataset + "'.");
    Id memspace{H5Screate_simple(3, count, nullptr), H5Sclose};
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(uint64_t(v->voxelCount()) * scalarSize(v->type), file);
    if (H5Dread(d.id, d.native, memspace.id, d.space, H5P_DEFAULT, buffer.get()) < 0)
        fail(file, "cannot read dataset '" + dataset + "' (corrupt or truncated file).");
    v->data = buffer.get();
    v->owner = buffer;
    v->mapped = false;
}

// Contiguous, unfiltered, already in memory layout: the bytes in the file are the samples, and
// they are mapped when the options allow. Returns whether v holds them mapped.
bool mapContiguous(const Dataset& d, hid_t file_type, uint64_t bytes, const std::string& file,
                   const VolumeLoadOptions& options, Volume* v) {
    Id dcpl{H5Dget_create_plist(d.id), H5Pclose};
    const haddr_t offset = H5Dget_offset(d.id);
    if (!(options.allow_mmap && H5Pget_layout(dcpl.id) == H5D_CONTIGUOUS && H5Pget_nfilters(dcpl.id) == 0 &&
          offset != HADDR_UNDEF && H5Dget_storage_size(d.id) == bytes && H5Tequal(file_type, d.native) > 0))
        return false;
    volume_detail::SampleSource src;
    src.path = file;
    src.named_as = file;
    src.byte_skip = uint64_t(offset);
    src.big_endian = volume_detail::hostIsBigEndian();
    src.offset_field = "dataset offset";
    src.dims_field = "dataspace";
    volume_detail::readSamples(src, options, v);
    return v->mapped;
}

// Every sample, through the library.
void readAllSamples(const Dataset& d, uint64_t bytes, const std::string& file, const std::string& dataset, Volume* v) {
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(bytes, file);
    if (H5Dread(d.id, d.native, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.get()) < 0)
        fail(file, "cannot read dataset '" + dataset + "' (corrupt or truncated file).");
    v->data = buffer.get();
    v->owner = buffer;
    v->mapped = false;
}

Volume readDataset(const std::string& file, const std::string& dataset, const VolumeLoadOptions& options,
                   const ZRangeChooser* choose, std::array<size_t, 3>* full, size_t* z_first) {
    std::lock_guard<std::mutex> lock(hdf5Mutex());
    QuietErrors quiet;
    const std::string name = file + ":" + dataset;
    if (dataset.empty()) fail(name, "no dataset named after the ':' (expected FILE.h5:/path/to/dataset).");
    if (H5Fis_hdf5(file.c_str()) <= 0) fail(file, "cannot open as an HDF5 file (missing or not HDF5).");
    Id f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    if (f.id < 0) fail(file, "cannot open as an HDF5 file.");
    requireDatasetPath(f.id, file, dataset);
    Id d{H5Dopen2(f.id, dataset.c_str(), H5P_DEFAULT), H5Dclose};
    if (d.id < 0) fail(file, "'" + dataset + "' is not a dataset.");
    Id space{H5Dget_space(d.id), H5Sclose};
    const int rank = H5Sget_simple_extent_ndims(space.id);
    if (rank != 3)
        fail(file, "dataset '" + dataset + "' has rank " + std::to_string(rank) + " (dataspace), expected 3.");
    Dataset set{d.id, space.id, -1, {}};
    H5Sget_simple_extent_dims(space.id, set.dims, nullptr);

    Volume v;
    v.source = name;
    v.dims = {size_t(set.dims[2]), size_t(set.dims[1]), size_t(set.dims[0])};
    Id ftype{H5Dget_type(d.id), H5Tclose};
    if (!scalarTypeOf(ftype.id, &v.type, &set.native))
        fail(file, "dataset '" + dataset + "' has a type (class " + std::to_string(int(H5Tget_class(ftype.id))) +
                       ", " + std::to_string(H5Tget_size(ftype.id)) +
                       " bytes) isoplane does not read; it reads 8..32-bit integers, float and double.");
    const uint64_t bytes = volume_detail::checkedByteCount(v.dims, v.type, file, "dataspace");
    const std::string problem = hdf5_extent::problem(f.id, d.id, uint64_t(v.voxelCount()) * H5Tget_size(ftype.id));
    if (!problem.empty()) fail(file, "dataset '" + dataset + "' " + problem + ".");
    readSpacing(d.id, file, dataset, &v);
    if (choose) {
        readPlanes(set, file, dataset, *choose, full, z_first, &v);
        return v;
    }
    if (!mapContiguous(set, ftype.id, bytes, file, options, &v)) readAllSamples(set, bytes, file, dataset, &v);
    return v;
}

}  // namespace
}  // namespace isoplane
