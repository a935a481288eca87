// SPDX-License-Identifier: BSD-3-Clause
// HDF5 export and import of tables (formats/table/table_hdf5.h; layout: formats/table/HDF5.md),
// HDF5 1.10 C API.
#include "formats/table/table_hdf5.h"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "runtime/regular_file.h"
#include "runtime/table_reader.h"
#include "formats/hdf5_extent.h"
#include "formats/table/table_writer.h"
#include "runtime/indexing.h"
#include "runtime/symmetry.h"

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

constexpr int kDeflateLevel = 6;
constexpr const char* kFormatVersion = "1.1";
constexpr const char* kVertexOrder = "vertex i of the unit cell is (x, y, z) = ((i >> 2) & 1, (i >> 1) & 1, i & 1)";

// A chunked dataset of rows x cols (cols == 0: one dimension), shuffled and deflated so that the
// file is about as small as the zstd-compressed table file; empty datasets stay contiguous (a
// chunk cannot have a zero dimension). Returns the open dataset for its attributes.
hid_t writeDataset(hid_t where, const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols,
                   const std::string& path) {
    const int rank = cols ? 2 : 1;
    const hsize_t dims[2] = {rows, cols};
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    Handle create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (rows > 0) {
        // About 256 KiB of raw data per chunk: large enough for deflate, small enough that
        // reading a few entries decompresses little.
        const hsize_t row_bytes = H5Tget_size(type) * (cols ? cols : 1);
        const hsize_t chunk_rows = std::max<hsize_t>(1, std::min<hsize_t>(rows, (hsize_t(1) << 18) / row_bytes));
        const hsize_t chunk[2] = {chunk_rows, cols};
        if (H5Pset_chunk(create, rank, chunk) < 0) throw Error(path + ": cannot chunk the dataset " + name);
        if (H5Tget_size(type) > 1 && H5Pset_shuffle(create) < 0) throw Error(path + ": cannot shuffle the dataset " + name);
        if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Pset_deflate(create, kDeflateLevel) < 0)
            throw Error(path + ": cannot compress the dataset " + name);
    }
    const hid_t set = H5Dcreate2(where, name, type, space, H5P_DEFAULT, create, H5P_DEFAULT);
    if (set < 0 || (rows > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)) {
        if (set >= 0) H5Dclose(set);
        throw Error(path + ": cannot write the dataset " + name);
    }
    return set;
}

void writeAttribute(hid_t where, const char* name, hid_t type, const void* value, hsize_t count = 0) {
    Handle space(count ? H5Screate_simple(1, &count, nullptr) : H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attr < 0 || H5Awrite(attr, type, value) < 0) throw Error(std::string("cannot write the attribute ") + name);
}

// Variable-length UTF-8: h5py reads it as str, MATLAB as char (fixed-length strings came back as
// bytes in h5py).
hid_t utf8StringType() {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    return type;
}

void writeStringAttribute(hid_t where, const char* name, const std::string& value) {
    Handle type(utf8StringType(), H5Tclose);
    const char* text = value.c_str();
    writeAttribute(where, name, type, &text);
}

void writeStringListAttribute(hid_t where, const char* name, const std::vector<std::string>& values) {
    Handle type(utf8StringType(), H5Tclose);
    std::vector<const char*> texts;
    for (const std::string& v : values) texts.push_back(v.c_str());
    writeAttribute(where, name, type, texts.data(), texts.size());
}

// The description and units every dataset carries.
void describe(hid_t set, const std::string& description, const std::string& units) {
    Handle closer(set, H5Dclose);
    writeStringAttribute(set, "description", description);
    writeStringAttribute(set, "units", units);
}

// /symmetry: the 48 symmetries of the cube in runtime/symmetry.h's numbering, which remap words use.
void writeSymmetryGroup(hid_t file, const std::string& path) {
    Handle group(H5Gcreate2(file, "symmetry", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (group < 0) throw Error(path + ": cannot create the group /symmetry");
    writeStringAttribute(group, "description",
                         "the 48 symmetries of the unit cube, index = 8 * axis permutation + flip mask; symmetry g "
                         "maps point p to q with q[k] = p[axis[k]], or 1 - p[axis[k]] when flip[k] is 1");
    std::vector<uint8_t> vertex, axis, flip;
    std::vector<int8_t> matrix;
    for (const CubeSymmetry& g : cubeSymmetries()) {
        vertex.insert(vertex.end(), g.vertex, g.vertex + 8);
        axis.insert(axis.end(), g.axis, g.axis + 3);
        flip.insert(flip.end(), g.flip, g.flip + 3);
        for (int row = 0; row < 3; ++row) matrix.insert(matrix.end(), g.matrix[row], g.matrix[row] + 3);
    }
    describe(writeDataset(group, "vertex", H5T_NATIVE_UINT8, vertex.data(), kSymmetryCount, 8, path),
             "vertex[g][i]: the vertex that vertex i moves to; a tuple moves with its vertices, "
             "(g.v)[vertex[g][i]] = v[i]", "vertex index");
    describe(writeDataset(group, "axis", H5T_NATIVE_UINT8, axis.data(), kSymmetryCount, 3, path),
             "axis[g][k]: the coordinate of p that q[k] is taken from", "axis index (0 x, 1 y, 2 z)");
    describe(writeDataset(group, "flip", H5T_NATIVE_UINT8, flip.data(), kSymmetryCount, 3, path),
             "flip[g][k]: 1 when q[k] = 1 - p[axis[k]]", "0 or 1");
    {
        const hsize_t dims[3] = {kSymmetryCount, 3, 3};
        Handle space(H5Screate_simple(3, dims, nullptr), H5Sclose);
        const hid_t set = H5Dcreate2(group, "matrix", H5T_NATIVE_INT8, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (set < 0 || H5Dwrite(set, H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, matrix.data()) < 0) {
            if (set >= 0) H5Dclose(set);
            throw Error(path + ": cannot write the dataset /symmetry/matrix");
        }
        describe(set, "matrix[g]: the signed permutation matrix M of g (normals map as n -> M n; a normal of g.v "
                      "maps back to v's orientation as M^T n)", "1");
    }
}

// The tuple each entry stands for, in the entry's own orientation (its normal is the normal of
// this tuple): full and paper entries are numbered by their tuple; an exact entry is its class's
// representative, reached from any paper-form tuple p of the class by the symmetry (and
// complement) of remap word p (runtime/SPEC.md section 5). The paper-form tuples are
// enumerated in paper-index order, the order of the paper's sum formula.
std::vector<uint8_t> entryRepresentatives(const OpenedTableFile& f, const std::string& path) {
    const TableFileHeader& h = f.header;
    const int r = int(h.range);
    const uint64_t n = h.entry_count;
    std::vector<uint8_t> out(8 * n, 0);
    if (Scheme(h.scheme) == Scheme::Full) {
        for (uint64_t i = 0; i < n; ++i) fullUnrank(i, r, &out[8 * i]);
        return out;
    }
    const PaperIndexer paper(r);
    std::vector<uint8_t> done(f.sections.remap ? n : 0, 0);
    uint64_t p = 0, found = 0;
    uint8_t c[8];
    for (int a = 0; a < r; ++a)
        for (int b = a; b < r; ++b)
            for (int cc = b; cc < r; ++cc)
                for (int d = cc; d < r; ++d)
                    for (int rest = 0, s = r - a, count = s * s * s * s; rest < count; ++rest, ++p) {
                        c[0] = uint8_t(a), c[1] = uint8_t(b), c[2] = uint8_t(cc), c[4] = uint8_t(d);
                        c[3] = uint8_t(a + rest / (s * s * s)), c[5] = uint8_t(a + rest / (s * s) % s);
                        c[6] = uint8_t(a + rest / s % s), c[7] = uint8_t(a + rest % s);
                        if (!f.sections.remap) {
                            std::memcpy(&out[8 * p], c, 8);
                            continue;
                        }
                        const uint32_t word = f.sections.remap[p];
                        if (word == kRemapMissing) continue;
                        const uint32_t cls = remapClass(word);
                        if (done[cls]) continue;
                        uint8_t* u = &out[8 * uint64_t(cls)];
                        applySymmetry(int(remapSymmetry(word)), c, u);
                        if (remapComplement(word))
                            for (int k = 0; k < 8; ++k) u[k] = uint8_t(r - 1 - u[k]);
                        done[cls] = 1;
                        ++found;
                    }
    if (p != paper.entryCount()) throw Error(path + ": the paper enumeration disagrees with the paper count");
    if (f.sections.remap && found != n)
        throw Error(path + ": " + std::to_string(n - found) + " entries are reached by no remap word");
    return out;
}

// A scalar string attribute, variable-length (version 1.1) or fixed-length (version 1.0 files).
std::string readStringAttribute(hid_t file, const char* name, const std::string& path) {
    Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    if (attr < 0) throw Error(path + ": lacks the attribute '" + name + "'");
    Handle type(H5Aget_type(attr), H5Tclose);
    Handle space(H5Aget_space(attr), H5Sclose);
    if (H5Tget_class(type) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1)
        throw Error(path + ": attribute '" + name + "' is not one string");
    if (H5Tis_variable_str(type) > 0) {
        Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(mem, H5T_VARIABLE);
        H5Tset_cset(mem, H5Tget_cset(type));  // HDF5 converts no character set into another
        char* text = nullptr;
        if (H5Aread(attr, mem, &text) < 0 || !text) throw Error(path + ": cannot read the attribute '" + name + "'");
        const std::string out(text);
        H5free_memory(text);
        return out;
    }
    // Fixed-length: the size is the file's word; the attributes this reader knows are short.
    if (H5Tget_size(type) > 4096) throw Error(path + ": attribute '" + name + "' is longer than 4096 bytes");
    std::vector<char> buffer(H5Tget_size(type) + 1, 0);
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem, buffer.size());
    H5Tset_cset(mem, H5Tget_cset(type));
    if (H5Aread(attr, mem, buffer.data()) < 0) throw Error(path + ": cannot read the attribute '" + name + "'");
    return std::string(buffer.data());
}

template <class T>
T readNumberAttribute(hid_t file, const char* name, hid_t mem_type, const std::string& path) {
    Handle attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
    if (attr < 0) throw Error(path + ": lacks the attribute '" + name + "'");
    Handle space(H5Aget_space(attr), H5Sclose);
    if (H5Sget_simple_extent_npoints(space) != 1) throw Error(path + ": attribute '" + name + "' is not one number");
    T value{};
    if (H5Aread(attr, mem_type, &value) < 0) throw Error(path + ": cannot read the attribute '" + name + "'");
    return value;
}

constexpr hsize_t kMaxEntryErrorColumns = 256;

// Before anything of the dataset is allocated: a numeric type, and no more elements declared
// than its bytes in the file can hold (rows and cols bounded by the caller, so the product
// cannot overflow).
void checkDeclaredExtent(hid_t file, hid_t set, const char* name, hsize_t rows, hsize_t cols, const std::string& path) {
    const std::string what = path + ": dataset /" + name;
    Handle type(H5Dget_type(set), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type);
    const size_t type_bytes = H5Tget_size(type);
    if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || type_bytes == 0 || type_bytes > 8)
        throw Error(what + " is not of a numeric type");
    const std::string problem = hdf5_extent::problem(file, set, uint64_t(rows) * uint64_t(cols ? cols : 1) * type_bytes);
    if (!problem.empty()) throw Error(what + " of " + std::to_string(rows) + " rows " + problem);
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
    if (cols > kMaxEntryErrorColumns)
        throw Error(path + ": dataset /" + std::string(name) + " has " + std::to_string(cols) + " columns, more than " +
                    std::to_string(kMaxEntryErrorColumns));
    const bool shape_ok = dims[0] == rows && (rank == 1 ? cols == 0 || cols == 1 : dims[1] == cols);
    if (!shape_ok)
        throw Error(path + ": dataset /" + std::string(name) + " has " + std::to_string(dims[0]) + " rows, expected " +
                    std::to_string(rows));
    checkDeclaredExtent(file, set, name, rows, cols, path);
    out.resize(size_t(rows) * size_t(cols ? cols : 1));
    if (rows > 0 && H5Dread(set, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
        throw Error(path + ": cannot read the dataset /" + std::string(name));
    return true;
}

// The root group's attributes: what the file is and the table's parameters.
void writeTableAttributes(hid_t file, const TableFileHeader& h) {
    writeStringAttribute(file, "format", "isoplane-table");
    writeStringAttribute(file, "format_version", kFormatVersion);
    writeStringAttribute(file, "description",
                         "Isoplane table of Durkin & Hughes 1994 (section 4.1): for every class of quantized cell "
                         "8-tuples, the plane approximating the isosurface at the level. Layout: formats/table/HDF5.md");
    const int32_t r = int32_t(h.range), scene = h.flags & kHeaderFlagSceneSubset ? 1 : 0;
    const uint64_t n = h.entry_count, index_count = h.index_count;
    writeAttribute(file, "r", H5T_NATIVE_INT32, &r);
    writeAttribute(file, "level", H5T_NATIVE_DOUBLE, &h.level);
    writeAttribute(file, "scene_subset", H5T_NATIVE_INT32, &scene);
    writeAttribute(file, "entry_count", H5T_NATIVE_UINT64, &n);
    writeAttribute(file, "index_count", H5T_NATIVE_UINT64, &index_count);
    writeStringAttribute(file, "method", methodName(Method(h.method)));
    writeStringAttribute(file, "scheme", schemeName(Scheme(h.scheme)));
    writeStringAttribute(file, "generator", h.generator);
    writeStringAttribute(file, "vertex_order", kVertexOrder);
}

// /normal and /area: the entries' planes.
void writeEntryPlanes(hid_t file, const OpenedTableFile& f, const std::string& path) {
    const uint64_t n = f.header.entry_count;
    std::vector<float> normal(3 * n), area(n);
    for (uint64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) normal[3 * i + k] = f.sections.geometry[i].normal[k];
        area[i] = f.sections.geometry[i].area;
    }
    describe(writeDataset(file, "normal", H5T_NATIVE_FLOAT, normal.data(), n, 3, path),
             "unit normal (nx, ny, nz) of the entry's plane (runtime/SPEC.md section 4.2), pointing "
             "towards values above the level, in the orientation of the entry's representative tuple; 0 for "
             "empty and ambiguous entries",
             "1 (unit vector; x, y, z as in vertex_order)");
    describe(writeDataset(file, "area", H5T_NATIVE_FLOAT, area.data(), n, 0, path),
             "area of the plane inside the unit cell, 0 to sqrt(2)", "cell edge^2");
}

// /flags, with the names, values and meanings of its bits.
void writeEntryFlags(hid_t file, const OpenedTableFile& f, const std::string& path) {
    const hid_t set = writeDataset(file, "flags", H5T_NATIVE_UINT8, f.sections.flags, f.header.entry_count, 0, path);
    Handle closer(set, H5Dclose);
    writeStringAttribute(set, "description", "EntryFlag bits of each entry; bits 3-7 are reserved, zero");
    writeStringAttribute(set, "units", "bit mask");
    writeStringListAttribute(set, "flag_names", {"empty", "ambiguous", "hole"});
    const uint8_t values[3] = {kFlagEmpty, kFlagAmbiguous, kFlagHole};
    writeAttribute(set, "flag_values", H5T_NATIVE_UINT8, values, 3);
    writeStringListAttribute(set, "flag_meanings",
                             {"the cell does not straddle the level: area 0, normal 0",
                              "straddles, but the fit's gradient vanishes or the fit is rank-deficient",
                              "straddles, but the plane misses the cell: area 0"});
}

// /residual and /representative: each entry's fit residual and the tuple it stands for.
void writeResidualsAndRepresentatives(hid_t file, const OpenedTableFile& f, const std::string& path) {
    const uint64_t n = f.header.entry_count;
    describe(writeDataset(file, "residual", H5T_NATIVE_FLOAT, f.sections.residuals, n, 0, path),
             "sum of squared residuals of the least-squares fit over the marked vertices (0 for the "
             "vector-area method)",
             "quantization step^2");
    const std::vector<uint8_t> tuples = entryRepresentatives(f, path);
    describe(writeDataset(file, "representative", H5T_NATIVE_UINT8, tuples.data(), n, 8, path),
             "the 8-tuple (v0..v7, each 0..r-1) each entry stands for, in its own orientation: its class's "
             "smallest tuple (exact schemes), its paper-form tuple (paper) or its tuple (full)",
             "quantization step");
}

// /remap, /scene_classes and /entry_errors, each when the table has the section.
void writeOptionalSections(hid_t file, const OpenedTableFile& f, const std::string& path) {
    const uint64_t n = f.header.entry_count;
    if (f.sections.remap)
        describe(writeDataset(file, "remap", H5T_NATIVE_UINT32, f.sections.remap, f.header.index_count, 0, path),
                 "for each paper index p: class | symmetry << 24 | complement << 30; symmetry (a row of "
                 "/symmetry) takes the paper-form tuple of p to the class's representative; 0xFFFFFFFF: a "
                 "class absent from a scene subset",
                 "bit fields");
    if (f.sections.scene_classes)
        describe(writeDataset(file, "scene_classes", H5T_NATIVE_UINT32, f.sections.scene_classes, n, 0, path),
                 "the full table's class index of each held entry", "entry index");
    if (f.sections.entry_errors)
        describe(writeDataset(file, "entry_errors", H5T_NATIVE_FLOAT, f.sections.entry_errors, n,
                              f.sections.entry_error_stride, path),
                 "per-entry errors of the plane against the cell's trilinear isosurface (tableerror --write), "
                 "one column per measure in the order of EntryErrorColumn in tablegen/entry_error.h "
                 "(docs/design/table-error.md)", "per column: cell edge^2 for areas, radians for angles");
}

// The bytes of the finished in-memory file.
std::vector<uint8_t> fileImage(hid_t file, const std::string& path) {
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) throw Error(path + ": cannot finish the HDF5 file in memory");
    const ssize_t bytes = H5Fget_file_image(file, nullptr, 0);
    if (bytes <= 0) throw Error(path + ": cannot take the HDF5 file's image");
    std::vector<uint8_t> image(static_cast<size_t>(bytes));
    if (H5Fget_file_image(file, image.data(), image.size()) != bytes)
        throw Error(path + ": cannot take the HDF5 file's image");
    return image;
}

// The rows of /area, checked against what the table's parameters allow before anything of
// that size is allocated.
uint64_t declaredEntryCount(hid_t file, const TableParameters& p, const std::string& h5_path) {
    if (H5Lexists(file, "area", H5P_DEFAULT) <= 0) throw Error(h5_path + ": lacks the dataset /area");
    Handle set(H5Dopen2(file, "area", H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(space) != 1) throw Error(h5_path + ": dataset /area is not one-dimensional");
    H5Sget_simple_extent_dims(space, dims, nullptr);
    const uint64_t full = expectedEntryCount(p.scheme, p.r), n = dims[0];
    if (p.scene_subset ? n > full : n != full)
        throw Error(h5_path + ": dataset /area declares " + std::to_string(n) + " entries; scheme " +
                    schemeName(p.scheme) + " at r = " + std::to_string(p.r) + " has " +
                    (p.scene_subset ? "at most " : "") + std::to_string(full));
    return n;
}

}  // namespace

void exportTableHdf5(const std::string& table_path, const std::string& h5_path) {
    quietErrors();
    const OpenedTableFile f = openTableFile(table_path, Verify::Full);
    checkDestination(h5_path, "HDF5 file");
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
        writeTableAttributes(file, f.header);
        writeEntryPlanes(file, f, h5_path);
        writeEntryFlags(file, f, h5_path);
        writeResidualsAndRepresentatives(file, f, h5_path);
        writeOptionalSections(file, f, h5_path);
        writeSymmetryGroup(file, h5_path);
        image = fileImage(file, h5_path);
    }
    writeFileAtomically(h5_path, image, "HDF5 file");
}

void importTableHdf5(const std::string& h5_path, const std::string& table_path, int zstd_level) {
    quietErrors();
    // libhdf5 opens the file by name, blocking: a FIFO is refused here first.
    const std::string problem = regularFileProblem(h5_path);
    if (!problem.empty()) throw Error(h5_path + ": is not a readable HDF5 file: " + problem);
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

    p.entry_count = declaredEntryCount(file, p, h5_path);
    std::vector<float> area;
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
