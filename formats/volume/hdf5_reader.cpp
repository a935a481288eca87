// SPDX-License-Identifier: BSD-3-Clause
// HDF5 datasets through the HDF5 C library (1.10 API).
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "formats/hdf5_extent.h"
#include "runtime/regular_file.h"

#include <hdf5.h>

#include <dlfcn.h>
#include <fcntl.h>
#include <limits.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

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

namespace {

constexpr const char* kCheckHelper = "isoplane-hdf5-check";

bool isExecutable(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string folderOf(const std::string& path) {
    const size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

}  // namespace

std::vector<std::string> helperFolders() {
    std::vector<std::string> out;
    if (const char* env = std::getenv("ISOPLANE_LIBEXEC")) out.push_back(env);
    Dl_info info {};
    if (dladdr(reinterpret_cast<const void*>(&helperFolders), &info) != 0 && info.dli_fname) {
        char real[PATH_MAX];
        const std::string self = ::realpath(info.dli_fname, real) ? real : info.dli_fname;
        const std::string here = folderOf(self);
        for (const std::string& f : {here, here + "/bin", here + "/../bin", here + "/../libexec/isoplane"})
            out.push_back(f);
    }
    char exe[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) out.push_back(folderOf(std::string(exe, size_t(n))));
#ifdef ISOPLANE_INSTALL_LIBEXEC_DIR
    out.push_back(ISOPLANE_INSTALL_LIBEXEC_DIR);
#endif
#ifdef ISOPLANE_INSTALL_BIN_DIR
    out.push_back(ISOPLANE_INSTALL_BIN_DIR);
#endif
#ifdef ISOPLANE_BUILD_BIN_DIR
    out.push_back(ISOPLANE_BUILD_BIN_DIR);
#endif
    return out;
}

namespace {


std::string findCheckHelper(const std::string& file) {
    std::string looked;
    for (const std::string& folder : helperFolders()) {
        const std::string path = folder + "/" + kCheckHelper;
        if (isExecutable(path)) return path;
        looked += (looked.empty() ? "" : ", ") + folder;
    }
    fail(file, std::string("cannot read it in a separate process first: the helper program '") + kCheckHelper +
                   "' is in none of " + looked + " (set ISOPLANE_LIBEXEC to its folder, or turn the isolation off).");
}

// Starts the helper on file:dataset with no descriptor but /dev/null for 0..2.
pid_t spawnCheck(const std::string& helper, const std::string& file, const std::string& dataset) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    for (int fd = 0; fd < 3; ++fd) posix_spawn_file_actions_addopen(&actions, fd, "/dev/null", fd == 0 ? O_RDONLY : O_WRONLY, 0);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);
    std::vector<char*> argv = {const_cast<char*>(helper.c_str()), const_cast<char*>(file.c_str()),
                               const_cast<char*>(dataset.c_str()), nullptr};
    pid_t child = -1;
    const int err = posix_spawn(&child, helper.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) fail(file, "cannot start '" + helper + "' to read it in a separate process: " + std::strerror(err) + ".");
    return child;
}

// The child's wait status, or kills and reaps it once `seconds` have passed and fails.
int waitForCheck(pid_t child, double seconds, const std::string& file, const std::string& helper) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    auto pause = std::chrono::microseconds(200);
    while (true) {
        int status = 0;
        const pid_t got = waitpid(child, &status, WNOHANG);
        if (got == child) return status;
        if (got < 0 && errno != EINTR)
            fail(file, "lost the process '" + helper + "' that reads it first: " + std::strerror(errno) + ".");
        if (std::chrono::steady_clock::now() >= deadline) {
            kill(child, SIGKILL);
            while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
            }
            char limit[32];
            std::snprintf(limit, sizeof limit, "%g", seconds);
            fail(file, std::string("the HDF5 library did not finish reading it within ") + limit +
                           " s in a separate process (stopped): the file is malformed or too slow to read.");
        }
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::microseconds(20000));
    }
}

}  // namespace

Volume loadHdf5(const std::string& file, const std::string& dataset, const VolumeLoadOptions& options) {
    if (options.isolate_hdf5) {
        // The same read in a helper process started by posix_spawn (a fork of a process whose
        // other threads may hold locks can deadlock in the child); only a death by signal matters
        // here, an ordinary error being reported by the read below with its message.
        const std::string problem = regularFileProblem(file);
        if (!problem.empty()) fail(file, problem + ".");
        const std::string helper = findCheckHelper(file);
        const int status = waitForCheck(spawnCheck(helper, file, dataset), options.hdf5_check_seconds, file, helper);
        if (WIFSIGNALED(status))
            fail(file, std::string("made the HDF5 library crash while reading it (") + strsignal(WTERMSIG(status)) +
                           "): the file is malformed.");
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
    // libhdf5 opens the file by name, blocking: a FIFO is refused here first.
    const std::string not_regular = regularFileProblem(file);
    if (!not_regular.empty()) fail(file, not_regular + ".");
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
    const std::string extent_problem = hdf5_extent::problem(f.id, d.id, uint64_t(v.voxelCount()) * H5Tget_size(ftype.id));
    if (!extent_problem.empty()) fail(file, "dataset '" + dataset + "' " + extent_problem + ".");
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
