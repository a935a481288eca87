// SPDX-License-Identifier: BSD-3-Clause
// Small shared helpers for the command-line programs: strict number parsing and lists such as
// "2..10" or "2,4,8". Every failure throws isoplane::Error naming the option.
#pragma once

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {
namespace cli {

inline double parseNumber(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') throw Error("option " + option + ": '" + text + "' is not a number");
    return value;
}

// parseNumber for options whose value must be finite: strtod reads "nan" and "inf" as numbers,
// and a NaN would otherwise pass for "not given" wherever NaN means "use the default".
inline double parseFiniteNumber(const std::string& option, const std::string& text) {
    const double value = parseNumber(option, text);
    if (!std::isfinite(value)) throw Error("option " + option + ": '" + text + "' is not a finite number");
    return value;
}

inline int parseInt(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const long value = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || value < -1000000000L || value > 1000000000L)
        throw Error("option " + option + ": '" + text + "' is not an integer");
    return int(value);
}

inline std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t pos = text.find(sep, start);
        out.push_back(text.substr(start, pos - start));
        if (pos == std::string::npos) return out;
        start = pos + 1;
    }
}

// "2..10", "2,4,8" or "8", every value in min..max. The bounds are checked on the endpoints,
// before a range is expanded, so that "2..1000000000" is refused at once instead of after
// building a billion-element list.
inline std::vector<int> parseIntList(const std::string& option, const std::string& text, int min, int max) {
    std::vector<int> out;
    auto bounded = [&](const std::string& number, const std::string& part) {
        const int v = parseInt(option, number);
        if (v < min || v > max)
            throw Error("option " + option + ": " + std::to_string(v) + (part != number ? " (in '" + part + "')" : "") +
                        " is outside " + std::to_string(min) + ".." + std::to_string(max));
        return v;
    };
    for (const std::string& part : split(text, ',')) {
        const size_t dots = part.find("..");
        if (dots == std::string::npos) {
            out.push_back(bounded(part, part));
            continue;
        }
        const int lo = bounded(part.substr(0, dots), part), hi = bounded(part.substr(dots + 2), part);
        if (hi < lo) throw Error("option " + option + ": empty range '" + part + "'");
        for (int i = lo; i <= hi; ++i) out.push_back(i);
    }
    return out;
}

// Takes the value of an option at argv[i], advancing i.
inline std::string value(int argc, char** argv, int& i) {
    if (i + 1 >= argc) throw Error(std::string("option ") + argv[i] + " needs a value");
    return argv[++i];
}

}  // namespace cli
}  // namespace isoplane
