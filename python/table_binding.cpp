// SPDX-License-Identifier: BSD-3-Clause
// isoplane.Table and isoplane.generate: table files opened for look-ups (runtime/isoplane.h) and
// written by the generator (tablegen/generate.h), with batch look-ups on numpy arrays.
#include "python/bindings.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "common/parallel.h"
#include "runtime/isoplane.h"
#include "runtime/methods.h"
#include "tablegen/generate.h"

namespace isoplane {
namespace python {
namespace {

// A C-contiguous uint8 array whose last axis has 8 entries: the tuples a look-up reads. Other
// integer dtypes and layouts are converted (a copy, checked before narrowing so that 256 is not
// taken for 0); anything else is a TypeError. A uint8 C-contiguous array is used in place, so its
// values are checked later, block by block, by checkedLookups.
py::array_t<uint8_t, py::array::c_style> tupleArray(py::handle obj, int r, size_t* count) {
    py::module_ np = py::module_::import("numpy");
    py::array any = py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj) : py::array(np.attr("asarray")(obj));
    const char kind = any.dtype().kind();
    if (kind != 'u' && kind != 'i')
        throw py::type_error("tuples must be an integer array (uint8), not " + py::str(any.dtype()).cast<std::string>());
    if (any.ndim() < 1 || any.shape(any.ndim() - 1) != 8)
        throw py::value_error("tuples must have shape (n, 8): 8 vertex values per cell (vertex i at x = i>>2&1, "
                              "y = i>>1&1, z = i&1), got shape " + py::str(any.attr("shape")).cast<std::string>());
    if (kind == 'i' || any.dtype().itemsize() != 1) {
        // numpy releases the GIL inside min, max and casts, so another thread could write the
        // caller's array between the check and the narrowing: both read a private copy.
        any = py::reinterpret_borrow<py::array>(np.attr("array")(any, py::arg("copy") = true));
        py::object lo = any.attr("min")(), hi = any.attr("max")();
        if (any.size() > 0 && (lo.cast<long long>() < 0 || hi.cast<long long>() >= r))
            throw py::value_error("tuple values must lie in 0.." + std::to_string(r - 1) + " (the table's range r = " +
                                  std::to_string(r) + "); found " + py::str(lo).cast<std::string>() + ".." +
                                  py::str(hi).cast<std::string>());
    }
    auto tuples = py::array_t<uint8_t, py::array::c_style>::ensure(np.attr("ascontiguousarray")(any, "uint8"));
    if (!tuples) throw py::error_already_set();
    *count = size_t(tuples.size()) / 8;
    return tuples;
}

// Tuples per block of checkedLookups: 32 KiB of tuples, which stay in the first-level cache
// between their copy, their check and their look-ups.
constexpr size_t kTupleBlock = 4096;

// Runs lookupBlock(tuples, first, count) over the n tuples at p in blocks, each block first copied
// out of the caller's memory and its values checked against r in the copy: the look-ups read
// exactly the bytes that were checked, so another thread writing the array meanwhile (the GIL is
// released) cannot make them index past the table. Returns -1, or the first value >= r found, at
// which point no later block is looked up.
template <class LookupBlock>
int checkedLookups(const uint8_t* p, size_t n, int r, LookupBlock lookupBlock) {
    uint8_t copy[8 * kTupleBlock];
    for (size_t start = 0; start < n; start += kTupleBlock) {
        const size_t k = std::min(kTupleBlock, n - start);
        std::memcpy(copy, p + 8 * start, 8 * k);
        uint8_t hi = 0;
        for (size_t i = 0; i < 8 * k; ++i) hi = copy[i] > hi ? copy[i] : hi;
        if (hi >= r) return hi;
        lookupBlock(copy, start, k);
    }
    return -1;
}

[[noreturn]] void outOfRange(int r, int found) {
    throw py::value_error("tuple values must lie in 0.." + std::to_string(r - 1) + " (the table's range r = " +
                          std::to_string(r) + "); found " + std::to_string(found));
}

// The shape of the result arrays: the tuples' leading axes, then `tail`.
std::vector<py::ssize_t> resultShape(const py::array& tuples, std::vector<py::ssize_t> tail) {
    std::vector<py::ssize_t> shape(tuples.shape(), tuples.shape() + tuples.ndim() - 1);
    shape.insert(shape.end(), tail.begin(), tail.end());
    return shape;
}

Method methodArg(const std::string& name) {
    Method m;
    if (!parseMethod(name, &m))
        throw py::value_error("unknown method '" + name + "' (" + methodNameList() + ")");
    return m;
}

Scheme schemeArg(const std::string& name) {
    Scheme s;
    if (!parseScheme(name, &s)) throw py::value_error("unknown scheme '" + name + "' (full, paper, exact48, exact96)");
    return s;
}

Table openTable(const PathArg& path, const std::string& verify, const std::string& load) {
    if (verify != "full" && verify != "structure")
        throw py::value_error("verify must be 'full' (every checksum) or 'structure' (header and directory)");
    if (load != "map" && load != "read") throw py::value_error("load must be 'map' or 'read'");
    py::gil_scoped_release release;
    return Table::open(path, verify == "full" ? Verify::Full : Verify::Structure, load == "map" ? Load::Map : Load::Read);
}

py::dict tableInfo(const Table& t) {
    const TableInfo& i = t.info();
    py::dict d;
    d["r"] = i.r;
    d["level"] = i.level;
    d["method"] = methodName(i.method);
    d["scheme"] = schemeName(i.scheme);
    d["entries"] = i.entries;
    d["index_entries"] = i.index_entries;
    d["scene_subset"] = i.scene_subset;
    d["generator"] = i.generator;
    static const char* const kCacheUse[] = {"none", "hit", "written", "unavailable", "refused"};
    d["cache"] = kCacheUse[size_t(i.cache)];
    d["cache_file"] = i.cache_file;
    d["cache_message"] = i.cache_message;
    return d;
}

void setTableCache(bool enabled, py::object folder, uint64_t max_bytes) {
    TableCacheSettings settings;
    settings.enabled = enabled;
    settings.folder = folder.is_none() ? std::string() : py::str(folder).cast<std::string>();
    settings.max_bytes = max_bytes;
    setTableCacheSettings(settings);
}

// Table.lookup: the full results of every tuple, as isoplane.Lookup's five arrays.
py::object lookupFull(const Table& t, py::handle obj) {
    size_t n = 0;
    const auto tuples = tupleArray(obj, t.range(), &n);
    py::array_t<float> normal(resultShape(tuples, {3})), area(resultShape(tuples, {}));
    py::array_t<uint8_t> flags(resultShape(tuples, {}));
    py::array_t<float> residual(resultShape(tuples, {}));
    py::array_t<uint32_t> entry(resultShape(tuples, {}));
    float *pn = normal.mutable_data(), *pa = area.mutable_data(), *pr = residual.mutable_data();
    uint8_t* pf = flags.mutable_data();
    uint32_t* pe = entry.mutable_data();
    const uint8_t* pt = tuples.data();
    int bad;
    {
        py::gil_scoped_release release;
        // In blocks, so that the full results stay in cache between look-up and scatter.
        std::vector<LookupResult> block(kTupleBlock);
        bad = checkedLookups(pt, n, t.range(), [&](const uint8_t* copy, size_t start, size_t k) {
            t.lookupFullBatch(copy, k, block.data());
            for (size_t i = 0; i < k; ++i) {
                const LookupResult& res = block[i];
                const size_t j = start + i;
                pn[3 * j] = res.plane.normal[0], pn[3 * j + 1] = res.plane.normal[1], pn[3 * j + 2] = res.plane.normal[2];
                pa[j] = res.plane.area;
                pf[j] = res.flags;
                pr[j] = res.residual;
                pe[j] = res.entry;
            }
        });
    }
    if (bad >= 0) outOfRange(t.range(), bad);
    return py::module_::import("isoplane").attr("Lookup")(normal, area, flags, residual, entry);
}

py::array_t<float> lookupPlanes(const Table& t, py::handle obj) {
    size_t n = 0;
    const auto tuples = tupleArray(obj, t.range(), &n);
    py::array_t<float> planes(resultShape(tuples, {4}));
    static_assert(sizeof(Isoplane) == 4 * sizeof(float), "an Isoplane is 4 floats");
    Isoplane* out = reinterpret_cast<Isoplane*>(planes.mutable_data());
    const uint8_t* pt = tuples.data();
    int bad;
    {
        py::gil_scoped_release release;
        bad = checkedLookups(pt, n, t.range(),
                             [&](const uint8_t* copy, size_t start, size_t k) { t.lookupBatch(copy, k, out + start); });
    }
    if (bad >= 0) outOfRange(t.range(), bad);
    return planes;
}

std::string tableRepr(const Table& t) {
    const TableInfo& i = t.info();
    return "<isoplane.Table r=" + std::to_string(i.r) + " " + methodName(i.method) + " " + schemeName(i.scheme) +
           " level=" + py::str(py::float_(i.level)).cast<std::string>() + " entries=" + std::to_string(i.entries) + ">";
}

Table generateAndOpen(const PathArg& path, int r, const std::string& method, const std::string& scheme,
                      py::object level, int zstd_level, int threads) {
    if (r < kMinRange || r > kMaxRange) throw py::value_error("r must be 2..10");
    if (zstd_level < 0 || zstd_level > 19) throw py::value_error("zstd_level must be 0 (uncompressed) .. 19");
    if (threads < 0) throw py::value_error("threads must be >= 0 (0: every core)");
    const Method m = methodArg(method);
    const Scheme s = schemeArg(scheme);
    const double l = level.is_none() ? midpointLevel(r) : level.cast<double>();
    py::gil_scoped_release release;
    generateTableFile(path, s, r, m, l, zstd_level, threads > 0 ? threads : defaultThreadCount());
    return Table::open(path, Verify::Full);
}

std::string standardName(int r, const std::string& method, const std::string& scheme, py::object level) {
    return standardTableName(r, methodArg(method), schemeArg(scheme),
                             level.is_none() ? midpointLevel(r) : level.cast<double>());
}

constexpr const char* kLookupDoc = R"doc(
Looks up cells: tuples is an (n, 8) integer array (uint8 is used in place; more leading axes are
allowed) of quantized vertex values in 0..r-1, vertex i at (x, y, z) = (i>>2&1, i>>1&1, i&1).
Returns Lookup(normal (n, 3) float32, area (n,) float32, flags (n,) uint8, residual (n,) float32,
entry (n,) uint32), each equal to Table::lookupFull (flags: 1 empty, 2 ambiguous, 4 hole,
8 missing). The GIL is released during the look-ups.)doc";

constexpr const char* kGenerateDoc = R"doc(
Generates one table and writes it atomically to path, as tablegen does (same bytes for the same
parameters and compression; default zstd level 3 like tablegen's); returns it opened. level
defaults to (r-1)/2. The GIL is released while generating.)doc";

}  // namespace

void bindTable(py::module_& m) {
    // The method rows (runtime/methods.h), for callers that list or validate a method= argument.
    py::list methods, standard;
    for (const MethodRow& row : kMethodRows) {
        methods.append(row.name);
        if (row.standard) standard.append(row.name);
    }
    m.attr("methods") = py::tuple(methods);
    m.attr("standard_methods") = py::tuple(standard);
    m.attr("Lookup") = py::module_::import("collections").attr("namedtuple")("Lookup", "normal area flags residual entry");

    py::class_<Table>(m, "Table", "An isoplane table file opened for look-ups (runtime/SPEC.md).")
        .def_static("open", &openTable, py::arg("path"), py::arg("verify") = "full", py::arg("load") = "map",
                    "Opens a table file; verify='full' checks every section checksum, 'structure' only the header and "
                    "directory. Raises isoplane.Error naming the file on any problem.")
        .def_property_readonly("info", &tableInfo,
                               "dict: r, level, method, scheme, entries, index_entries, scene_subset, generator, "
                               "cache (none, hit, written, unavailable, refused), cache_file, cache_message")
        .def_property_readonly("r", &Table::range)
        .def_property_readonly("level", &Table::level)
        .def("lookup", &lookupFull, py::arg("tuples"), kLookupDoc)
        .def("lookup_planes", &lookupPlanes, py::arg("tuples"),
             "The fast path: an (n, 4) float32 array of (nx, ny, nz, area) per tuple, written by Table::lookupBatch "
             "straight into the result (no flags or residuals).")
        .def("__repr__", &tableRepr);

    m.def("generate", &generateAndOpen, py::arg("path"), py::arg("r") = 8, py::arg("method") = "edge-crossings",
          py::arg("scheme") = "exact48", py::arg("level") = py::none(), py::arg("zstd_level") = 3,
          py::arg("threads") = 0, kGenerateDoc);
    m.def("set_table_cache", &setTableCache, py::arg("enabled") = true, py::arg("folder") = py::none(),
          py::arg("max_bytes") = 0,
          "Sets the decompressed-table cache for this process, in place of the environment's ISOPLANE_TABLE_CACHE, "
          "ISOPLANE_CACHE_DIR and ISOPLANE_CACHE_MAX_MB: on or off, its folder (absolute; None: the environment's) "
          "and its size bound in bytes (0: the environment's, 1 GiB by default). Raises isoplane.Error for a "
          "relative folder.");
    m.def("reset_table_cache", &resetTableCacheSettings, "Back to the environment's table cache settings.");
    m.def("standard_table_name", &standardName, py::arg("r") = 8, py::arg("method") = "edge-crossings",
          py::arg("scheme") = "exact48", py::arg("level") = py::none(),
          "The file name isorender looks for, e.g. isoplane-r8-edge-crossings-exact48-L3.5.iptab.");
}

}  // namespace python
}  // namespace isoplane
