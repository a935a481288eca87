// SPDX-License-Identifier: BSD-3-Clause
// The table manifest's parser (tablegen/manifest.h).
#include "tablegen/manifest.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

namespace isoplane {
namespace {

bool parseCount(const std::string& field, uint64_t* out) {
    if (field.empty() || field.size() > 19) return false;  // 19 digits always fit in 64 bits
    uint64_t v = 0;
    for (char c : field) {
        if (c < '0' || c > '9') return false;
        v = v * 10 + uint64_t(c - '0');
    }
    *out = v;
    return true;
}

}  // namespace

std::vector<ManifestRow> parseManifest(const std::string& text, const std::string& name) {
    std::vector<ManifestRow> rows;
    std::set<std::string> seen;
    size_t line_no = 0;
    for (size_t start = 0; start < text.size();) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        start = end + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        const std::string where = name + ": line " + std::to_string(line_no);
        std::vector<std::string> f;
        for (size_t a = 0;;) {
            const size_t b = line.find('\t', a);
            f.push_back(line.substr(a, b == std::string::npos ? std::string::npos : b - a));
            if (b == std::string::npos) break;
            a = b + 1;
        }
        if (f.size() != 8)
            throw Error(where + " has " + std::to_string(f.size()) +
                        " tab-separated fields; a manifest row has 8 (file, r, method, scheme, level, entries, bytes, "
                        "sha256).");
        ManifestRow row;
        row.file = f[0];
        if (row.file.empty() || row.file.find('/') != std::string::npos || row.file == "." || row.file == "..")
            throw Error(where + ": the file name '" + row.file + "' is not a bare file name.");
        uint64_t r = 0;
        if (!parseCount(f[1], &r) || r < uint64_t(kMinRange) || r > uint64_t(kMaxRange))
            throw Error(where + ": r '" + f[1] + "' is not an integer in 2..10.");
        row.r = int(r);
        if (!parseMethod(f[2], &row.method)) throw Error(where + ": unknown method '" + f[2] + "'.");
        if (!parseScheme(f[3], &row.scheme)) throw Error(where + ": unknown scheme '" + f[3] + "'.");
        errno = 0;
        char* stop = nullptr;
        row.level = f[4].empty() ? NAN : std::strtod(f[4].c_str(), &stop);
        if (f[4].empty() || *stop != '\0' || errno != 0 || !std::isfinite(row.level) || row.level < 0 ||
            row.level > row.r - 1)
            throw Error(where + ": level '" + f[4] + "' is not a finite number in 0..r-1 = 0.." +
                        std::to_string(row.r - 1) + ".");
        if (!parseCount(f[5], &row.entries)) throw Error(where + ": entries '" + f[5] + "' is not a decimal count.");
        if (!parseCount(f[6], &row.bytes)) throw Error(where + ": bytes '" + f[6] + "' is not a decimal count.");
        row.sha256 = f[7];
        bool hex = row.sha256.size() == 64;
        for (char c : row.sha256) hex = hex && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
        if (!hex) throw Error(where + ": the sha256 field is not 64 lowercase hexadecimal digits.");
        if (!seen.insert(row.file).second) throw Error(where + " lists '" + row.file + "' a second time.");
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace isoplane
