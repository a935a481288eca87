// SPDX-License-Identifier: BSD-3-Clause
// The JSON writer (common/json.h).
#include "common/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace isoplane {
namespace json {
namespace {

// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), or 0 when the bytes there are not one.
size_t utf8Length(const std::string& s, size_t i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // bounds of the second byte
    if (c < 0x80) return 1;
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) n = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) n = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return 0;
    if (i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k) {
        const unsigned char b = static_cast<unsigned char>(s[i + k]);
        if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return 0;
    }
    return n;
}

}  // namespace

std::string quote(const std::string& text) {
    std::string out = "\"";
    for (size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        const size_t n = utf8Length(text, i);
        if (n == 0) {
            out += "\\ufffd";
            ++i;
            continue;
        }
        if (c == '"' || c == '\\') {
            out += '\\';
            out += char(c);
        } else if (c == '\n') {
            out += "\\n";
        } else if (c == '\t') {
            out += "\\t";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c < 0x20 || c == 0x7F) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            out += buf;
        } else {
            out.append(text, i, n);
        }
        i += n;
    }
    return out + "\"";
}

std::string number(double value, const char* format) {
    if (!std::isfinite(value)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, value);
    return buf;
}

std::string shortestNumber(double value) {
    if (!std::isfinite(value)) return "null";
    char buf[32];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, value);
        if (std::strtod(buf, nullptr) == value) break;
    }
    return buf;
}

Object& Object::member(const char* key, const std::string& json_text) {
    const bool spaced = spacing_ == Spacing::Spaced;
    if (!body_.empty()) body_ += spaced ? ", " : ",";
    body_ += quote(key);
    body_ += spaced ? ": " : ":";
    body_ += json_text;
    return *this;
}

Object& Object::add(const char* key, const std::string& text) { return member(key, quote(text)); }
Object& Object::add(const char* key, bool value) { return member(key, value ? "true" : "false"); }
Object& Object::add(const char* key, long long value) { return member(key, std::to_string(value)); }
Object& Object::add(const char* key, unsigned long long value) { return member(key, std::to_string(value)); }
Object& Object::add(const char* key, double value, const char* format) { return member(key, number(value, format)); }
Object& Object::addJson(const char* key, const std::string& json_text) { return member(key, json_text); }

std::string array(const std::vector<std::string>& json_values, Spacing spacing) {
    std::string out = "[";
    for (size_t i = 0; i < json_values.size(); ++i) {
        if (i) out += spacing == Spacing::Spaced ? ", " : ",";
        out += json_values[i];
    }
    return out + "]";
}

}  // namespace json
}  // namespace isoplane
