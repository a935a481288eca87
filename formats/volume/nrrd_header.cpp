// SPDX-License-Identifier: BSD-3-Clause
// NRRD header parsing, after the NRRD0005 format definition (teem.sourceforge.net/nrrd/format.html)
// restricted to what SPEC.md lists: 3-D scalar volumes, raw or gzip encoding.
#include "formats/volume/nrrd.h"

#include "formats/volume/sample_io.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

namespace isoplane {

using volume_detail::fail;

namespace {

std::string trim(const std::string& s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return s.substr(b, e - b);
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        size_t j = i;
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j > i) out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

// Every NRRD0005 type spelling; the integer width is what matters, so "short" is int16.
const std::map<std::string, ScalarType>& typeNames() {
    static const std::map<std::string, ScalarType> names = {
        {"char", ScalarType::Int8}, {"signed char", ScalarType::Int8}, {"int8", ScalarType::Int8},
        {"int8_t", ScalarType::Int8}, {"uchar", ScalarType::UInt8},
        {"unsigned char", ScalarType::UInt8}, {"uint8", ScalarType::UInt8},
        {"uint8_t", ScalarType::UInt8}, {"short", ScalarType::Int16},
        {"short int", ScalarType::Int16}, {"signed short", ScalarType::Int16},
        {"signed short int", ScalarType::Int16}, {"int16", ScalarType::Int16},
        {"int16_t", ScalarType::Int16}, {"ushort", ScalarType::UInt16},
        {"unsigned short", ScalarType::UInt16}, {"unsigned short int", ScalarType::UInt16},
        {"uint16", ScalarType::UInt16}, {"uint16_t", ScalarType::UInt16},
        {"int", ScalarType::Int32}, {"signed int", ScalarType::Int32},
        {"int32", ScalarType::Int32}, {"int32_t", ScalarType::Int32},
        {"uint", ScalarType::UInt32}, {"unsigned int", ScalarType::UInt32},
        {"uint32", ScalarType::UInt32}, {"uint32_t", ScalarType::UInt32},
        {"float", ScalarType::Float32}, {"double", ScalarType::Float64},
    };
    return names;
}

bool isKnownUnsupportedType(const std::string& t) {
    static const char* const names[] = {
        "longlong", "long long", "long long int", "signed long long", "signed long long int",
        "int64", "int64_t", "ulonglong", "unsigned long long", "unsigned long long int",
        "uint64", "uint64_t", "block"};
    for (const char* n : names)
        if (t == n) return true;
    return false;
}

// Fields that carry nothing a renderer of one scalar volume needs; SPEC.md lists them.
bool isIgnoredField(const std::string& name) {
    static const char* const names[] = {
        "content", "min", "max", "old min", "oldmin", "old max", "oldmax", "sample units",
        "sampleunits", "space units",
        "measurement frame", "thicknesses", "axis mins", "axismins", "axis maxs", "axismaxs",
        "centers", "centerings", "labels", "units", "kinds", "number", "block size", "blocksize"};
    for (const char* n : names)
        if (name == n) return true;
    return false;
}

struct Parser {
    const std::string& file;

    std::string where(const std::string& field) const { return "field '" + field + "'"; }

    uint64_t parseCount(const std::string& field, const std::string& word) const {
        if (word.empty() || !std::isdigit(static_cast<unsigned char>(word[0])))
            fail(file, where(field) + " value '" + word + "' is not a non-negative integer.");
        errno = 0;
        char* end = nullptr;
        const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
        if (*end != '\0' || errno == ERANGE)
            fail(file, where(field) + " value '" + word + "' is not a non-negative integer.");
        return v;
    }

    double parseReal(const std::string& field, const std::string& word) const {
        char* end = nullptr;
        const double v = std::strtod(word.c_str(), &end);
        if (word.empty() || *end != '\0')
            fail(file, where(field) + " value '" + word + "' is not a number.");
        return v;
    }

    std::vector<std::string> perAxis(const std::string& field, const std::string& value,
                                     size_t dimension) const {
        std::vector<std::string> w = words(value);
        if (w.size() != dimension)
            fail(file, where(field) + " has " + std::to_string(w.size()) + " values, expected " +
                           std::to_string(dimension) + ".");
        return w;
    }

    // "(1,0,0)" -> its length; "none" -> NaN (a non-spatial axis).
    std::vector<double> direction(const std::string& word) const {
        if (word == "none") return {};
        if (word.size() < 3 || word.front() != '(' || word.back() != ')')
            fail(file, where("space directions") + " value '" + word +
                           "' is neither a vector '(a,b,c)' nor 'none'.");
        std::vector<double> v;
        size_t i = 1;
        while (i < word.size() - 1) {
            size_t j = word.find(',', i);
            if (j == std::string::npos || j > word.size() - 1) j = word.size() - 1;
            v.push_back(parseReal("space directions", word.substr(i, j - i)));
            i = j + 1;
        }
        for (double c : v)
            if (!std::isfinite(c))
                fail(file, where("space directions") + " vector '" + word + "' is not finite.");
        return v;
    }
};

// The header's fields by lower-case name, each value trimmed.
using FieldMap = std::map<std::string, std::string>;

bool isKnownField(const std::string& name) {
    static const char* const names[] = {
        "type", "dimension", "sizes", "spacings", "space directions", "space", "space dimension",
        "spacedimension", "space origin", "spaceorigin", "encoding", "endian",
        "data file", "datafile", "line skip", "lineskip", "byte skip", "byteskip"};
    for (const char* n : names)
        if (name == n) return true;
    return isIgnoredField(name);
}

// The magic line's version N of "NRRD000N".
int readMagic(const char* text, size_t size, const std::string& file) {
    if (size < 8 || std::string(text, 7) != "NRRD000" || text[7] < '1' || text[7] > '9')
        fail(file, "not a NRRD file (the first line must be a 'NRRD0001'..'NRRD0005' magic).");
    const int version = text[7] - '0';
    if (version > 5)
        fail(file, "NRRD version " + std::to_string(version) +
                       " is newer than the newest this reader knows (NRRD0005).");
    return version;
}

// The 'field: value' lines after the magic, up to the first blank line (which sets
// h->blank_line) or the end of the text; h->header_bytes counts the bytes read. Comments and
// key:=value pairs are skipped; an unknown or repeated field is an error.
FieldMap readFields(const char* text, size_t size, const std::string& file, NrrdHeader* h) {
    FieldMap fields;
    size_t pos = 0;
    bool first = true;
    while (pos < size) {
        size_t eol = pos;
        while (eol < size && text[eol] != '\n') ++eol;
        std::string line(text + pos, eol - pos);
        pos = eol < size ? eol + 1 : size;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (first) {
            first = false;
            if (trim(line).size() != 8)
                fail(file, "the magic line '" + trim(line).substr(0, 40) + "' is not a NRRD magic.");
            continue;
        }
        if (line.empty()) {
            h->blank_line = true;
            break;
        }
        if (line[0] == '#') continue;
        const size_t field_sep = line.find(": ");
        const size_t kv_sep = line.find(":=");
        if (kv_sep != std::string::npos && (field_sep == std::string::npos || kv_sep < field_sep))
            continue;  // key:=value pairs carry no geometry
        if (field_sep == std::string::npos)
            fail(file, "header line '" + line.substr(0, 60) + "' is not a 'field: value' line.");
        std::string name = line.substr(0, field_sep);
        for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
        const std::string value = trim(line.substr(field_sep + 2));
        if (fields.count(name)) fail(file, "field '" + name + "' appears twice.");
        if (!isKnownField(name)) fail(file, "field '" + name.substr(0, 60) + "' is not a NRRD field.");
        fields[name] = value;
    }
    h->header_bytes = pos;
    return fields;
}

// The stages below each read one group of fields into the header.
struct FieldReader {
    const std::string& file;
    const FieldMap& fields;
    Parser p{file};

    // The value of field a (or of its other spelling b), nullptr when absent.
    const std::string* get(const char* a, const char* b = nullptr) const {
        auto it = fields.find(a);
        if (it == fields.end() && b) it = fields.find(b);
        return it == fields.end() ? nullptr : &it->second;
    }
    const std::string& need(const char* name) const {
        const std::string* v = get(name);
        if (!v) fail(file, "field '" + std::string(name) + "' is missing.");
        return *v;
    }

    ScalarType type() const {
        const std::string& type = need("type");
        auto it = typeNames().find(type);
        if (it == typeNames().end()) {
            if (isKnownUnsupportedType(type))
                fail(file, "field 'type' is '" + type + "', which isoplane does not read (it reads "
                               "8, 16 and 32-bit integers, float and double).");
            fail(file, "field 'type' value '" + type.substr(0, 40) + "' is not a NRRD type.");
        }
        return it->second;
    }

    uint64_t dimension() const {
        const uint64_t dimension = p.parseCount("dimension", need("dimension"));
        if (dimension != 3 && dimension != 4)
            fail(file, "field 'dimension' is " + std::to_string(dimension) +
                           "; isoplane reads 3-D scalar volumes (or 4-D with one axis of size 1).");
        return dimension;
    }

    // h->dims from 'sizes'; returns the indices of the three spatial axes among the dimension
    // axes: a 4-D header with a size-1 first (component) or last (time) axis is a 3-D volume.
    std::array<size_t, 3> sizes(uint64_t dimension, NrrdHeader* h) const {
        const std::vector<std::string> size_words = p.perAxis("sizes", need("sizes"), dimension);
        std::vector<uint64_t> sizes;
        for (const std::string& w : size_words) sizes.push_back(p.parseCount("sizes", w));
        size_t dropped = dimension;
        if (dimension == 4) {
            if (sizes[0] == 1) dropped = 0;
            else if (sizes[3] == 1) dropped = 3;
            else
                fail(file, "field 'sizes' has 4 axes but neither the first nor the last has size 1; "
                           "isoplane reads scalar 3-D volumes.");
        }
        std::array<size_t, 3> spatial{};
        for (size_t a = 0, k = 0; a < dimension; ++a)
            if (a != dropped) spatial[k++] = a;
        for (int a = 0; a < 3; ++a) {
            if (sizes[spatial[a]] == 0 || sizes[spatial[a]] > (uint64_t(1) << 40))
                fail(file, "field 'sizes' value " + std::to_string(sizes[spatial[a]]) +
                               " is not a usable axis size.");
            h->dims[a] = size_t(sizes[spatial[a]]);
        }
        volume_detail::checkedByteCount(h->dims, h->type, file, "sizes");
        return spatial;
    }

    void spacings(const std::string& value, uint64_t dimension, const std::array<size_t, 3>& spatial,
                  NrrdHeader* h) const {
        const std::vector<std::string> w = p.perAxis("spacings", value, dimension);
        for (int a = 0; a < 3; ++a) {
            const std::string& s = w[spatial[a]];
            const double v = s == "nan" || s == "NaN" ? NAN : p.parseReal("spacings", s);
            if (!std::isfinite(v) || v == 0)
                fail(file, "field 'spacings' gives axis " + std::to_string(a) + " the spacing '" +
                               s + "'; isoplane needs a finite non-zero spacing on every axis.");
            h->spacing[a] = std::fabs(v);
            h->placement.axes[a][a] = v;  // a negative spacing runs the axis the other way
        }
        h->placement.source = "spacings";
    }

    // The spacing of each axis is its direction's length, and the directions are the placement
    // (loadNrrd applies it, refusing an oblique one). A sheared grid is refused here already.
    void spaceDirections(const std::string& value, uint64_t dimension, const std::array<size_t, 3>& spatial,
                         NrrdHeader* h) const {
        const std::vector<std::string> w = p.perAxis("space directions", value, dimension);
        std::array<std::vector<double>, 3> dir;
        for (int a = 0; a < 3; ++a) {
            dir[a] = p.direction(w[spatial[a]]);
            if (dir[a].empty())
                fail(file, "field 'space directions' gives spatial axis " + std::to_string(a) +
                               " the direction 'none'.");
            if (dir[a].size() != dir[0].size())
                fail(file, "field 'space directions' mixes vectors of different lengths.");
            double n2 = 0;
            for (double c : dir[a]) n2 += c * c;
            if (!(n2 > 0)) fail(file, "field 'space directions' gives axis " + std::to_string(a) + " a zero vector.");
            h->spacing[a] = std::sqrt(n2);
            if (dir[a].size() != 3)
                fail(file, "field 'space directions' has vectors of " + std::to_string(dir[a].size()) +
                               " components; isoplane places volumes in 3-D spaces.");
            for (int w = 0; w < 3; ++w) h->placement.axes[w][a] = dir[a][w];
        }
        h->placement.source = "space directions";
        for (int a = 0; a < 3; ++a)
            for (int b = a + 1; b < 3; ++b) {
                double d = 0;
                for (size_t c = 0; c < dir[a].size(); ++c) d += dir[a][c] * dir[b][c];
                if (std::fabs(d) > 1e-6 * h->spacing[a] * h->spacing[b])
                    fail(file, "field 'space directions' describes a sheared grid (axes " +
                                   std::to_string(a) + " and " + std::to_string(b) +
                                   " are not orthogonal); isoplane needs an axis-aligned grid.");
            }
    }

    void spacing(uint64_t dimension, const std::array<size_t, 3>& spatial, NrrdHeader* h) const {
        const std::string* spacings_value = get("spacings");
        const std::string* directions = get("space directions");
        if (spacings_value && directions)
            fail(file, "fields 'spacings' and 'space directions' are both given; NRRD allows one.");
        if (spacings_value) spacings(*spacings_value, dimension, spatial, h);
        if (directions) spaceDirections(*directions, dimension, spatial, h);
        space(directions != nullptr, h);
    }

    // 'space' names the world frame; patient frames are turned into RAS (VolumeOrientation), the
    // others kept as named. 'space origin' is the world position of the first sample.
    void space(bool have_directions, NrrdHeader* h) const {
        const std::string* name = get("space");
        const std::string* origin = get("space origin", "spaceorigin");
        if (const std::string* sd = get("space dimension", "spacedimension")) {
            if (name) fail(file, "fields 'space' and 'space dimension' are both given; NRRD allows one.");
            if (p.parseCount("space dimension", *sd) != 3)
                fail(file, "field 'space dimension' is " + *sd + "; isoplane places volumes in 3-D spaces.");
        }
        std::array<double, 3> flip{1, 1, 1};
        if (name) {
            h->space = *name;
            std::string n = *name;
            for (char& c : n) c = char(std::tolower(static_cast<unsigned char>(c)));
            if (n == "right-anterior-superior" || n == "ras") h->placement.frame = "RAS";
            else if (n == "left-anterior-superior" || n == "las") h->placement.frame = "RAS", flip = {-1, 1, 1};
            else if (n == "left-posterior-superior" || n == "lps") h->placement.frame = "RAS", flip = {-1, -1, 1};
            else if (n == "scanner-xyz" || n == "3d-right-handed" || n == "3d-left-handed") h->placement.frame = *name;
            else
                fail(file, "field 'space' is '" + name->substr(0, 40) + "'; isoplane reads the 3-D spaces "
                           "right-anterior-superior, left-anterior-superior, left-posterior-superior, scanner-xyz, "
                           "3D-right-handed and 3D-left-handed.");
        }
        if (origin) {
            const std::vector<double> o = p.direction(*origin);
            if (o.size() != 3) fail(file, "field 'space origin' is '" + origin->substr(0, 60) + "', expected (x,y,z).");
            for (int w = 0; w < 3; ++w) h->placement.origin[w] = o[w];
        }
        if (!have_directions && (name || origin) && h->placement.source == "none")
            h->placement.source = "space directions";  // identity steps of length 1 in a named frame
        for (int w = 0; w < 3; ++w) {
            h->placement.origin[w] *= flip[w];
            for (int a = 0; a < 3; ++a) h->placement.axes[w][a] *= flip[w];
        }
    }

    // 'encoding' and 'endian' (required for samples wider than a byte).
    void encoding(NrrdHeader* h) const {
        const std::string& encoding = need("encoding");
        if (encoding == "raw") h->gzip = false;
        else if (encoding == "gzip" || encoding == "gz") h->gzip = true;
        else if (encoding == "ascii" || encoding == "text" || encoding == "txt" || encoding == "hex" ||
                 encoding == "bzip2" || encoding == "bz2" || encoding == "zrl")
            fail(file, "field 'encoding' is '" + encoding + "'; isoplane reads raw and gzip only.");
        else fail(file, "field 'encoding' value '" + encoding.substr(0, 40) + "' is not a NRRD encoding.");

        if (const std::string* endian = get("endian")) {
            if (*endian == "little") h->big_endian = false;
            else if (*endian == "big") h->big_endian = true;
            else fail(file, "field 'endian' is '" + endian->substr(0, 40) + "', expected 'little' or 'big'.");
        } else if (scalarSize(h->type) > 1) {
            fail(file, "field 'endian' is missing; it is required for " +
                           std::to_string(scalarSize(h->type)) + "-byte samples.");
        }
    }

    // Where the samples are: 'line skip', 'byte skip' (-1: the last bytes, raw only) and 'data file'.
    void dataPlacement(NrrdHeader* h) const {
        if (const std::string* ls = get("line skip", "lineskip")) h->line_skip = p.parseCount("line skip", *ls);
        if (const std::string* bs = get("byte skip", "byteskip")) {
            if (*bs == "-1") {
                if (h->gzip) fail(file, "field 'byte skip' is -1, which NRRD allows only with raw encoding.");
                h->byte_skip = -1;
            } else {
                const uint64_t v = p.parseCount("byte skip", *bs);
                if (v > volume_detail::kMaxVolumeBytes) fail(file, "field 'byte skip' value " + *bs + " is too large.");
                h->byte_skip = int64_t(v);
            }
        }
        if (const std::string* df = get("data file", "datafile")) {
            const std::vector<std::string> w = words(*df);
            if (df->empty()) fail(file, "field 'data file' is empty.");
            if (w[0] == "LIST" || (w.size() >= 4 && w[0].find('%') != std::string::npos))
                fail(file, "field 'data file' names several files; isoplane reads one data file.");
            h->data_file = *df;
        }
    }
};

}  // namespace

NrrdHeader parseNrrdHeader(const char* text, size_t size, const std::string& file) {
    NrrdHeader h;
    h.version = readMagic(text, size, file);
    const FieldMap fields = readFields(text, size, file, &h);
    const FieldReader read{file, fields};
    h.type = read.type();
    const uint64_t dimension = read.dimension();
    const std::array<size_t, 3> spatial = read.sizes(dimension, &h);
    read.spacing(dimension, spatial, &h);
    read.encoding(&h);
    read.dataPlacement(&h);
    return h;
}

}  // namespace isoplane
