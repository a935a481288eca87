// SPDX-License-Identifier: BSD-3-Clause
// The .npy reader (SPEC.md, "NumPy .npy"), following the format description of numpy's
// numpy/lib/format.py: magic "\x93NUMPY", version, header length, a Python dict literal.
#include "formats/volume/npy.h"

#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"
#include "runtime/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

namespace isoplane {
namespace {

// numpy itself refuses headers above 10000 bytes unless told otherwise; a volume's is ~120.
constexpr uint64_t kMaxNpyHeaderBytes = 1 << 20;

// A cursor over the header dictionary; every failure names the file and what was expected.
class DictParser {
public:
    DictParser(const char* text, size_t size, const std::string& file)
        : begin_(text), p_(text), end_(text + size), file_(file) {}

    [[noreturn]] void fail(const std::string& what) const {
        volume_detail::fail(file_, "the .npy header " + what + " (header: " + excerpt() + ").");
    }
    void skipSpace() {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
    }
    bool accept(char c) {
        skipSpace();
        if (p_ < end_ && *p_ == c) return ++p_, true;
        return false;
    }
    void expect(char c, const char* where) {
        if (!accept(c)) fail(std::string("lacks '") + c + "' " + where);
    }
    std::string string(const char* what) {
        skipSpace();
        if (p_ >= end_ || (*p_ != '\'' && *p_ != '"')) fail(std::string("has no quoted string for ") + what);
        const char quote = *p_++;
        const char* start = p_;
        while (p_ < end_ && *p_ != quote) {
            if (*p_ == '\\') fail(std::string("has an escape sequence in ") + what);
            ++p_;
        }
        if (p_ >= end_) fail(std::string("has an unterminated string for ") + what);
        return std::string(start, p_++);
    }
    bool boolean(const char* key) {
        skipSpace();
        for (const char* word : {"True", "False"}) {
            const size_t n = std::strlen(word);
            if (size_t(end_ - p_) >= n && std::memcmp(p_, word, n) == 0) {
                p_ += n;
                return word[0] == 'T';
            }
        }
        fail(std::string("gives '") + key + "' a value that is neither True nor False");
    }
    // "(a, b, c)" with an optional trailing comma and Python 2's L suffixes.
    std::vector<uint64_t> tuple() {
        expect('(', "to open the 'shape' tuple");
        std::vector<uint64_t> out;
        while (!accept(')')) {
            skipSpace();
            if (p_ >= end_ || *p_ < '0' || *p_ > '9') fail("has a 'shape' entry that is not a whole number");
            uint64_t v = 0;
            while (p_ < end_ && *p_ >= '0' && *p_ <= '9') {
                if (v > (uint64_t(1) << 50)) fail("has a 'shape' entry too large for any volume");
                v = v * 10 + uint64_t(*p_++ - '0');
            }
            if (p_ < end_ && *p_ == 'L') ++p_;
            out.push_back(v);
            if (out.size() > 32) fail("has a 'shape' of more than 32 axes");
            if (!accept(',')) {
                expect(')', "to close the 'shape' tuple");
                break;
            }
        }
        return out;
    }
    bool atEnd() {
        skipSpace();
        return p_ == end_;
    }

private:
    // The header as printable text, for messages (the padding trimmed).
    std::string excerpt() const {
        std::string text;
        for (const char* q = begin_; q < end_ && text.size() < 200; ++q) text += (*q >= 0x20 && *q < 0x7f) ? *q : ' ';
        while (!text.empty() && text.back() == ' ') text.pop_back();
        return text.empty() ? "empty" : text;
    }

    const char* begin_;
    const char* p_;
    const char* end_;
    const std::string& file_;
};

// descr such as '<u2', '|u1', '>f8': byte order, kind, size.
void parseDescr(const std::string& descr, const std::string& file, NpyHeader* h) {
    auto refuse = [&](const std::string& why) {
        volume_detail::fail(file, "the .npy header's 'descr' is '" + descr + "', " + why +
                                      " (isoplane reads |u1 |i1 and <u2 <i2 <u4 <i4 <f4 <f8, or the same with >).");
    };
    if (descr.size() < 3) refuse("not a byte order, kind and size");
    const char order = descr[0], kind = descr[1];
    const std::string size_text = descr.substr(2);
    if (order != '<' && order != '>' && order != '|')
        refuse(order == '=' ? "native byte order, which a file cannot state" : "without a byte order '<', '>' or '|'");
    if (size_text != "1" && size_text != "2" && size_text != "4" && size_text != "8")
        refuse("a sample size isoplane does not read");
    const int size = size_text[0] - '0';
    ScalarType type;
    if (npyScalarType(kind, size_t(size), &type)) {
        if (size > 1 && order == '|') refuse("a multi-byte type without a byte order");
        h->type = type;
        h->big_endian = size > 1 && order == '>';
        return;
    }
    refuse("a type isoplane does not read");
}

}  // namespace

bool npyScalarType(char kind, size_t item_size, ScalarType* type) {
    static const struct {
        char kind;
        size_t size;
        ScalarType type;
    } types[] = {{'u', 1, ScalarType::UInt8},   {'i', 1, ScalarType::Int8},    {'u', 2, ScalarType::UInt16},
                 {'i', 2, ScalarType::Int16},   {'u', 4, ScalarType::UInt32},  {'i', 4, ScalarType::Int32},
                 {'f', 4, ScalarType::Float32}, {'f', 8, ScalarType::Float64}};
    for (const auto& t : types)
        if (t.kind == kind && t.size == item_size) return *type = t.type, true;
    return false;
}

NpyHeader parseNpyHeader(const uint8_t* bytes, size_t size, const std::string& file) {
    static const uint8_t kMagic[6] = {0x93, 'N', 'U', 'M', 'P', 'Y'};
    if (size < 10 || std::memcmp(bytes, kMagic, 6) != 0)
        volume_detail::fail(file, size < 10 ? "is shorter than the 10-byte .npy preamble."
                                            : "is not a .npy file (the magic \\x93NUMPY is missing).");
    NpyHeader h;
    h.major_version = bytes[6];
    if (h.major_version < 1 || h.major_version > 3)
        volume_detail::fail(file, ".npy format version " + std::to_string(bytes[6]) + "." + std::to_string(bytes[7]) +
                                      " is not one isoplane reads (1.0, 2.0, 3.0).");
    const size_t length_bytes = h.major_version == 1 ? 2 : 4;
    const size_t preamble = 8 + length_bytes;
    if (size < preamble) volume_detail::fail(file, "is truncated inside the .npy header length.");
    uint64_t header_len = 0;
    for (size_t i = 0; i < length_bytes; ++i) header_len |= uint64_t(bytes[8 + i]) << (8 * i);
    if (header_len > kMaxNpyHeaderBytes)
        volume_detail::fail(file, "the .npy header claims " + std::to_string(header_len) +
                                      " bytes, more than the 1 MiB isoplane accepts.");
    if (size - preamble < header_len)
        volume_detail::fail(file, "is truncated: the .npy header claims " + std::to_string(header_len) +
                                      " bytes but the file holds " + std::to_string(size - preamble) + " after the preamble.");
    h.data_offset = preamble + header_len;
    const char* text = reinterpret_cast<const char*>(bytes + preamble);
    if (header_len == 0 || text[header_len - 1] != '\n')
        volume_detail::fail(file, "the .npy header does not end with a newline.");

    DictParser dict(text, size_t(header_len), file);
    bool have_descr = false, have_order = false, have_shape = false;
    std::vector<uint64_t> shape;
    dict.expect('{', "at its start");
    while (!dict.accept('}')) {
        const std::string key = dict.string("a key");
        dict.expect(':', ("after the key '" + key + "'").c_str());
        if (key == "descr") {
            if (have_descr) dict.fail("names 'descr' twice");
            dict.skipSpace();
            if (dict.accept('['))
                dict.fail("gives a structured 'descr' (a list of fields), not one sample type");
            parseDescr(dict.string("'descr'"), file, &h);
            have_descr = true;
        } else if (key == "fortran_order") {
            if (have_order) dict.fail("names 'fortran_order' twice");
            h.fortran_order = dict.boolean("fortran_order");
            have_order = true;
        } else if (key == "shape") {
            if (have_shape) dict.fail("names 'shape' twice");
            shape = dict.tuple();
            have_shape = true;
        } else {
            dict.fail("has the key '" + key + "', which is not 'descr', 'fortran_order' or 'shape'");
        }
        if (!dict.accept(',')) {
            dict.expect('}', "to close the dictionary");
            break;
        }
    }
    if (!dict.atEnd()) dict.fail("has text after the dictionary's closing '}'");
    if (!have_descr) dict.fail("lacks the key 'descr'");
    if (!have_order) dict.fail("lacks the key 'fortran_order'");
    if (!have_shape) dict.fail("lacks the key 'shape'");
    if (shape.size() != 3)
        volume_detail::fail(file, "the .npy header's 'shape' has " + std::to_string(shape.size()) +
                                      " axes; a volume needs 3 (z, y, x).");
    for (int a = 0; a < 3; ++a) h.shape[size_t(a)] = size_t(shape[size_t(a)]);
    // The array numpy.load gives is indexed [z, y, x] whatever the order of its bytes.
    h.dims = {h.shape[2], h.shape[1], h.shape[0]};
    return h;
}

namespace {

// out[x + X*(y + Y*z)] = in[z + Z*(y + Y*x)]: a Fortran-order file's samples (z fastest) into the
// volume's layout (x fastest), in square tiles of x and z so that both sides stay in cache.
template <class T>
void transposeXz(const T* in, T* out, size_t X, size_t Y, size_t Z) {
    constexpr size_t kTile = 32;
    for (size_t y = 0; y < Y; ++y)
        for (size_t z0 = 0; z0 < Z; z0 += kTile)
            for (size_t x0 = 0; x0 < X; x0 += kTile) {
                const size_t z1 = std::min(Z, z0 + kTile), x1 = std::min(X, x0 + kTile);
                for (size_t z = z0; z < z1; ++z)
                    for (size_t x = x0; x < x1; ++x) out[x + X * (y + Y * z)] = in[z + Z * (y + Y * x)];
            }
}

// Replaces the samples of v, read in the file's order (z fastest), by the same samples x fastest.
void reorderFortran(Volume* v, const std::string& path) {
    const size_t X = v->dims[0], Y = v->dims[1], Z = v->dims[2];
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(uint64_t(v->voxelCount()) * scalarSize(v->type), path);
    switch (scalarSize(v->type)) {
        case 1: transposeXz(v->as<uint8_t>(), reinterpret_cast<uint8_t*>(buffer.get()), X, Y, Z); break;
        case 2: transposeXz(v->as<uint16_t>(), reinterpret_cast<uint16_t*>(buffer.get()), X, Y, Z); break;
        case 4: transposeXz(v->as<uint32_t>(), reinterpret_cast<uint32_t*>(buffer.get()), X, Y, Z); break;
        default: transposeXz(v->as<uint64_t>(), reinterpret_cast<uint64_t*>(buffer.get()), X, Y, Z); break;
    }
    v->data = buffer.get();
    v->owner = buffer;
    v->mapped = false;
}

}  // namespace

Volume loadNpy(const std::string& path, const VolumeLoadOptions& options) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) volume_detail::fail(path, problem + ".");
    // The preamble (at most 12 bytes) says how long the header is; then the header itself.
    std::vector<uint8_t> head(size_t(std::min<uint64_t>(uint64_t(st.st_size), 12 + kMaxNpyHeaderBytes)));
    size_t got = 0;
    while (got < head.size()) {
        const ssize_t n = pread(fd, head.data() + got, head.size() - got, off_t(got));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += size_t(n);
    }
    close(fd);
    const NpyHeader h = parseNpyHeader(head.data(), got, path);

    Volume v;
    v.dims = h.dims;
    v.type = h.type;
    v.source = path;
    const uint64_t bytes = volume_detail::checkedByteCount(v.dims, v.type, path, "shape");
    // numpy.save writes nothing after the samples, so extra bytes mean a wrong shape or type.
    if (uint64_t(st.st_size) > h.data_offset + bytes)
        volume_detail::fail(path, "the file holds " + std::to_string(st.st_size) + " bytes but the .npy header (shape " +
                                      std::to_string(h.shape[0]) + " x " + std::to_string(h.shape[1]) + " x " +
                                      std::to_string(h.shape[2]) + " " + scalarTypeName(v.type) + ") describes " +
                                      std::to_string(h.data_offset + bytes) + ".");
    volume_detail::SampleSource src;
    src.path = path;
    src.named_as = path;
    src.offset = h.data_offset;
    src.big_endian = h.big_endian;
    src.offset_field = "header length";
    src.dims_field = "shape";
    if (!h.fortran_order) {
        volume_detail::readSamples(src, options, &v);
        return v;
    }
    // A Fortran-order file holds the same [z, y, x] array with z varying fastest: read (or mapped)
    // as it lies, then reordered once.
    Volume as_stored = v;
    as_stored.dims = {v.dims[2], v.dims[1], v.dims[0]};
    volume_detail::readSamples(src, options, &as_stored);
    v.data = as_stored.data;
    v.owner = as_stored.owner;
    reorderFortran(&v, path);
    return v;
}

}  // namespace isoplane
