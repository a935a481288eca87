// SPDX-License-Identifier: BSD-3-Clause
// The one JSON writer of the project (the tools and the renderer's statistics): objects built
// key by key, every string escaped (RFC 8259), numbers printed with the printf format the caller
// chooses so that a tool's figures keep their digits, and non-finite numbers written as null
// (JSON has no NaN). Standard library only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace isoplane {
namespace json {

// `text` as a JSON string literal, quotes included: '"', '\\' and the control characters
// escaped; bytes that are not UTF-8 become U+FFFD, so that any file name gives valid JSON.
std::string quote(const std::string& text);

// `value` through the printf format `format` (one double conversion), or null when not finite.
std::string number(double value, const char* format = "%.17g");

// The shortest of %.15g, %.16g, %.17g that reads back as the same double; null when not finite.
std::string shortestNumber(double value);

enum class Spacing { Spaced, Compact };  // {"a": 1, "b": 2} or {"a":1,"b":2}

// One JSON object; keys are written in the order added (a key is not checked for repeats).
class Object {
public:
    explicit Object(Spacing spacing = Spacing::Spaced) : spacing_(spacing) {}

    Object& add(const char* key, const std::string& text);  // a string
    Object& add(const char* key, const char* text) { return add(key, std::string(text)); }
    Object& add(const char* key, bool value);
    Object& add(const char* key, int value) { return add(key, (long long)value); }
    Object& add(const char* key, unsigned value) { return add(key, (unsigned long long)value); }
    Object& add(const char* key, long value) { return add(key, (long long)value); }
    Object& add(const char* key, unsigned long value) { return add(key, (unsigned long long)value); }
    Object& add(const char* key, long long value);
    Object& add(const char* key, unsigned long long value);
    Object& add(const char* key, double value, const char* format = "%.17g");
    // A value that is JSON already: a nested object's or array's text.
    Object& addJson(const char* key, const std::string& json_text);

    std::string text() const { return "{" + body_ + "}"; }

private:
    Object& member(const char* key, const std::string& json_text);
    Spacing spacing_;
    std::string body_;
};

// "[a, b, c]" (Compact: "[a,b,c]") of values that are JSON already.
std::string array(const std::vector<std::string>& json_values, Spacing spacing = Spacing::Spaced);

}  // namespace json
}  // namespace isoplane
