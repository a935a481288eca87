// SPDX-License-Identifier: BSD-3-Clause
// Names of the enumerations in runtime/isoplane.h, as the tools and file names spell them.
#include <cstring>

#include "runtime/isoplane.h"
#include "runtime/methods.h"

namespace isoplane {
namespace {
constexpr unsigned kSchemeCount = unsigned(Scheme::Exact96) + 1;
constexpr const char* kSchemeNames[] = {"full", "paper", "exact48", "exact96"};
static_assert(sizeof kSchemeNames / sizeof *kSchemeNames == kSchemeCount, "one name per Scheme");
constexpr const char* kFlagNames[] = {"empty", "ambiguous", "hole", "missing"};
static_assert(sizeof kFlagNames / sizeof *kFlagNames == 4 && kFlagMissing == 1 << 3, "one name per flag bit");
}  // namespace

const char* methodName(Method m) {
    const unsigned i = unsigned(m);
    return i < unsigned(kMethodCount) ? kMethodRows[i].name : "unknown";
}

const char* schemeName(Scheme s) {
    const unsigned i = unsigned(s);
    return i < kSchemeCount ? kSchemeNames[i] : "unknown";
}

bool parseMethod(const std::string& name, Method* out) {
    for (const MethodRow& row : kMethodRows)
        if (name == row.name) return *out = row.method, true;
    return false;
}

bool parseScheme(const std::string& name, Scheme* out) {
    for (unsigned i = 0; i < kSchemeCount; ++i)
        if (name == kSchemeNames[i]) return *out = Scheme(i), true;
    return false;
}

std::string flagNames(uint8_t flags) {
    std::string out;
    for (unsigned bit = 0; bit < 4; ++bit) {
        if (!(flags >> bit & 1)) continue;
        if (!out.empty()) out += ',';
        out += kFlagNames[bit];
    }
    return out.empty() ? "-" : out;
}

}  // namespace isoplane
