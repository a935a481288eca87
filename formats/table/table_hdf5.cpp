// HDF5 export and import of tables (formats/table/table_hdf5.h), HDF5 1.10 C API.
#include "formats/table/table_hdf5.h"

#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "formats/table/table_reader.h"
#include "formats/table/table_writer.h"

namespace isoplane {
namespace {

// Closes an HDF5 handle at scope exit.
struct Handle {
    hid_t id;
    herr_t (*close)(hid_t);
    Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
    ~Handle() {
        if (id >= 0) close(id);
    }
    operator hid_t() const { return id; }
};

void quietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void writeDataset(hid_t file, const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols,
                  const std::string& path) {
    const hsize_t dims[2] = {rows, cols};
    Handle space(H5Screate_simple(cols ? 2 : 1, dims, nullptr), H5Sclose);
    Handle set(H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (set < 0 || (rows > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        throw Error(path + ": cannot write the dataset " + name);
}

void writeAttribute(hid_t file, const char* name, hid_t type, const void* value) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(attr, type, value);
}

void writeStringAttribute(hid_t file, const char* name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.size() + 1);
    writeAttribute(file, name, type, value.c_str());
}

std::string readStringAttribute(hid_t file, const char* name, const std::string& path) {
    Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    if (attr < 0) throw Error(path + ": lacks the attribute '" + name + "'");
    Handle type(H5Aget_type(attr), H5Tclose);
    if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0)
        throw Error(path + ": attribute '" + name + "' is not a fixed-length string");
    std::vector<char> buffer(H5Tget_size(type) + 1, 0);
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem, buffer.size());
    if (H5Aread(attr, mem, buffer.data()) < 0) throw Error(path + ": cannot read the attribute '" + name + "'");
    return std::string(buffer.data());
}

template <class T>
T readNumberAttribute(hid_t file, const char* name, hid_t mem_type, const std::string& path) {
    Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    if (attr < 0) throw Error(path + ": lacks the attribute '" + name + "'");
    T value{};
    if (H5Aread(attr, mem_type, &value) < 0) throw Error(path + ": cannot read the attribute '" + name + "'");
    return value;
}

// Reads a dataset of exactly rows x cols (cols == 0: one dimension) into out.
template <class T>
bool readDataset(hid_t file, const char* name, hid_t mem_type, hsize_t rows, hsize_t cols, std::vector<T>& out,
                 const std::string& path, bool required) {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) {
        if (required) throw Error(path + ": lacks the dataset /" + std::string(name));
        return false;
    }
    Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    if (rank < 1 || rank > 2) throw Error(path + ": dataset /" + std::string(name) + " has rank " + std::to_string(rank));
    H5Sget_simple_extent_dims(space, dims, nullptr);
    if (cols == 0 && rank == 2) cols = dims[1];  // free second dimension (entry_errors)
    const bool shape_ok = dims[0] == rows && (rank == 1 ? cols == 0 || cols == 1 : dims[1] == cols);
    if (!shape_ok)
        throw Error(path + ": dataset /" + std::string(name) + " has " + std::to_string(dims[0]) + " rows, expected " +
                    std::to_string(rows));
    out.resize(size_t(rows) * size_t(cols ? cols : 1));
    if (rows > 0 && H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw Error(path + ": cannot read the dataset /" + std::string(name));
    return true;
}

}  // namespace

void exportTableHdf5(const std::string& table_path, const std::string& h5_path) {
    quietErrors();
    const OpenedTableFile f = openTableFile(table_path, Verify::Full);
    checkDestination(h5_path, "HDF5 file");
    const TableFileHeader& h = f.header;
    // The file is built in memory (the core driver, no backing store) and written with the
    // atomic writer every other format uses. HDF5 then never writes to disk itself: a full disk
    // is one failed write(2) the writer reports and cleans up, not a half-flushed file that
    // HDF5's own close at exit trips over.
    std::vector<uint8_t> image;
    {
        Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
        if (access < 0 || H5Pset_fapl_core(access, 1 << 20, 0) < 0)
            throw Error(h5_path + ": cannot set up an in-memory HDF5 file");
        Handle file(H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose);
        if (file < 0) throw Error(h5_path + ": cannot create the HDF5 file");
        writeStringAttribute(file, "format", "isoplane-table");
        writeStringAttribute(file, "format_version", "1.0");
        const int32_t r = int32_t(h.range), scene = h.flags & kHeaderFlagSceneSubset ? 1 : 0;
        writeAttribute(file, "r", H5T_NATIVE_INT32, &r);
        writeAttribute(file, "level", H5T_NATIVE_DOUBLE, &h.level);
        writeAttribute(file, "scene_subset", H5T_NATIVE_INT32, &scene);
        writeStringAttribute(file, "method", methodName(Method(h.method)));
        writeStringAttribute(file, "scheme", schemeName(Scheme(h.scheme)));
        writeStringAttribute(file, "generator", h.generator);
        const uint64_t n = h.entry_count;
        std::vector<float> normal(3 * n), area(n);
        for (uint64_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) normal[3 * i + k] = f.sections.geometry[i].normal[k];
            area[i] = f.sections.geometry[i].area;
        }
        writeDataset(file, "normal", H5T_NATIVE_FLOAT, normal.data(), n, 3, h5_path);
        writeDataset(file, "area", H5T_NATIVE_FLOAT, area.data(), n, 0, h5_path);
        writeDataset(file, "flags", H5T_NATIVE_UINT8, f.sections.flags, n, 0, h5_path);
        writeDataset(file, "residual", H5T_NATIVE_FLOAT, f.sections.residuals, n, 0, h5_path);
        if (f.sections.remap) writeDataset(file, "remap", H5T_NATIVE_UINT32, f.sections.remap, h.index_count, 0, h5_path);
        if (f.sections.scene_classes)
            writeDataset(file, "scene_classes", H5T_NATIVE_UINT32, f.sections.scene_classes, n, 0, h5_path);
        if (f.sections.entry_errors)
            writeDataset(file, "entry_errors", H5T_NATIVE_FLOAT, f.sections.entry_errors, n,
                         f.sections.entry_error_stride, h5_path);
        if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw Error(h5_path + ": cannot finish the HDF5 file in memory");
        const ssize_t bytes = H5Fget_file_image(file, nullptr, 0);
        if (bytes <= 0) throw Error(h5_path + ": cannot take the HDF5 file's image");
        image.resize(size_t(bytes));
        if (H5Fget_file_image(file, image.data(), image.size()) != bytes)
            throw Error(h5_path + ": cannot take the HDF5 file's image");
    }
    writeFileAtomically(h5_path, image, "HDF5 file");
}

void importTableHdf5(const std::string& h5_path, const std::string& table_path, int zstd_level) {
    quietErrors();
    Handle file(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (file < 0) throw Error(h5_path + ": is not a readable HDF5 file");
    if (readStringAttribute(file, "format", h5_path) != "isoplane-table")
        throw Error(h5_path + ": attribute 'format' is not \"isoplane-table\"");
    const std::string version = readStringAttribute(file, "format_version", h5_path);
    if (version.rfind("1.", 0) != 0) throw Error(h5_path + ": has table format version " + version + "; this reader supports 1.x");
    TableParameters p;
    p.r = readNumberAttribute<int32_t>(file, "r", H5T_NATIVE_INT32, h5_path);
    p.level = readNumberAttribute<double>(file, "level", H5T_NATIVE_DOUBLE, h5_path);
    p.scene_subset = readNumberAttribute<int32_t>(file, "scene_subset", H5T_NATIVE_INT32, h5_path) != 0;
    if (!parseMethod(readStringAttribute(file, "method", h5_path), &p.method))
        throw Error(h5_path + ": attribute 'method' names no known method");
    if (!parseScheme(readStringAttribute(file, "scheme", h5_path), &p.scheme))
        throw Error(h5_path + ": attribute 'scheme' names no known scheme");
    if (p.r < kMinRange || p.r > kMaxRange) throw Error(h5_path + ": attribute 'r' = " + std::to_string(p.r) + " is outside 2..10");

    std::vector<float> area;
    if (H5Lexists(file, "area", H5P_DEFAULT) <= 0) throw Error(h5_path + ": lacks the dataset /area");
    {
        Handle set(H5Dopen2(file, "area", H5P_DEFAULT), H5Dclose);
        Handle space(H5Dget_space(set), H5Sclose);
        hsize_t dims[2] = {0, 0};
        if (H5Sget_simple_extent_ndims(space) != 1) throw Error(h5_path + ": dataset /area is not one-dimensional");
        H5Sget_simple_extent_dims(space, dims, nullptr);
        p.entry_count = dims[0];
    }
    const uint64_t n = p.entry_count;
    std::vector<float> normal, residual, errors;
    std::vector<uint8_t> flags;
    std::vector<uint32_t> remap, scene_classes;
    readDataset(file, "area", H5T_NATIVE_FLOAT, n, 0, area, h5_path, true);
    readDataset(file, "normal", H5T_NATIVE_FLOAT, n, 3, normal, h5_path, true);
    readDataset(file, "flags", H5T_NATIVE_UINT8, n, 0, flags, h5_path, true);
    readDataset(file, "residual", H5T_NATIVE_FLOAT, n, 0, residual, h5_path, true);
    const bool exact = p.scheme == Scheme::Exact48 || p.scheme == Scheme::Exact96;
    if (exact) {
        p.index_count = expectedEntryCount(Scheme::Paper, p.r);
        readDataset(file, "remap", H5T_NATIVE_UINT32, p.index_count, 0, remap, h5_path, true);
    }
    if (p.scene_subset) readDataset(file, "scene_classes", H5T_NATIVE_UINT32, n, 0, scene_classes, h5_path, true);
    const bool has_errors = readDataset(file, "entry_errors", H5T_NATIVE_FLOAT, n, 0, errors, h5_path, false);

    std::vector<Isoplane> geometry(n);
    for (uint64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) geometry[i].normal[k] = normal[3 * i + k];
        geometry[i].area = area[i];
    }
    std::vector<SectionPayload> sections;
    auto add = [&](SectionKind kind, uint32_t bytes, uint64_t count, const void* data) {
        SectionPayload s;
        s.kind = kind, s.element_bytes = bytes, s.element_count = count, s.data = data;
        sections.push_back(std::move(s));
    };
    add(SectionKind::Geometry, sizeof(Isoplane), n, geometry.data());
    add(SectionKind::Flags, 1, n, flags.data());
    add(SectionKind::Residual, 4, n, residual.data());
    if (exact) add(SectionKind::Remap, 4, p.index_count, remap.data());
    if (p.scene_subset) add(SectionKind::SceneClasses, 4, n, scene_classes.data());
    if (has_errors) add(SectionKind::EntryErrors, 4, errors.size(), errors.data());
    // Written to a temporary name first and fully verified, so that an HDF5 file that breaks a
    // rule the header checks cannot (flags, remap words) never becomes a table file.
    checkDestination(table_path, "table file");
    const std::string temporary = table_path + ".import." + std::to_string(getpid());
    TemporaryFileGuard guard(temporary);
    writeTableFile(temporary, p, sections, zstd_level);
    try {
        openTableFile(temporary, Verify::Full);
    } catch (const Error& e) {
        throw Error(h5_path + ": imports to an invalid table: " + e.what());
    }
    if (std::rename(temporary.c_str(), table_path.c_str()) != 0)
        throw Error(table_path + ": cannot rename the imported table into place");
    guard.release();
}

}  // namespace isoplane
