// SPDX-License-Identifier: BSD-3-Clause
// The sample types a Volume holds, as one list of rows: each row names the enumerator, its C++
// type and the names SPEC.md accepts for it. scalarSize, scalarTypeName, parseScalarType and
// visitScalar are generated from the rows, so that code meeting a type it does not know yet is a
// compile error in one place (the enumerator without a row) rather than a silent default in a
// switch. Adding a sample type: an enumerator and a row here (docs/design/registries.md lists
// what else reads the type).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace isoplane {

enum class ScalarType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

// X(enumerator, C++ type, name, the C name SPEC.md also accepts), in enumerator order.
#define ISOPLANE_SCALAR_TYPES(X)                  \
    X(Int8, int8_t, "int8", "char")               \
    X(UInt8, uint8_t, "uint8", "uchar")           \
    X(Int16, int16_t, "int16", "short")           \
    X(UInt16, uint16_t, "uint16", "ushort")       \
    X(Int32, int32_t, "int32", "int")             \
    X(UInt32, uint32_t, "uint32", "uint")         \
    X(Float32, float, "float32", "float")         \
    X(Float64, double, "float64", "double")

// The C++ type of a sample type, passed to visitScalar's callable: `typename decltype(tag)::type`.
template <class T>
struct ScalarTag {
    using type = T;
};

struct ScalarTypeRow {
    ScalarType type;
    const char* name;    // "int8", ..., "float64": what volinfo and the docs print
    const char* c_name;  // "char", "uchar", ...: NRRD's and the C spellings, also accepted
    size_t size;         // bytes per sample
};

#define ISOPLANE_SCALAR_ROW(enumerator, T, name, c_name) ScalarTypeRow{ScalarType::enumerator, name, c_name, sizeof(T)},
constexpr ScalarTypeRow kScalarTypes[] = {ISOPLANE_SCALAR_TYPES(ISOPLANE_SCALAR_ROW)};
#undef ISOPLANE_SCALAR_ROW
constexpr size_t kScalarTypeCount = sizeof kScalarTypes / sizeof *kScalarTypes;
static_assert(kScalarTypeCount == size_t(ScalarType::Float64) + 1, "one row per ScalarType");

// f(ScalarTag<T>{}) for the C++ type T of `type`; every call of f must return the same type.
// Throws std::invalid_argument for a value outside the enumeration (a corrupted ScalarType).
template <class F>
decltype(auto) visitScalar(ScalarType type, F&& f) {
    switch (type) {
#define ISOPLANE_SCALAR_CASE(enumerator, T, name, c_name) \
    case ScalarType::enumerator: return std::forward<F>(f)(ScalarTag<T>{});
        ISOPLANE_SCALAR_TYPES(ISOPLANE_SCALAR_CASE)
#undef ISOPLANE_SCALAR_CASE
    }
    throw std::invalid_argument("visitScalar: ScalarType " + std::to_string(int(type)) + " has no row");
}

constexpr bool scalarRowsInEnumeratorOrder() {
    for (size_t i = 0; i < kScalarTypeCount; ++i)
        if (size_t(kScalarTypes[i].type) != i) return false;
    return true;
}
static_assert(scalarRowsInEnumeratorOrder(), "kScalarTypes[i] is the row of ScalarType(i)");

// Every row's name, in row order, joined by `separator`: "int8 uint8 ... float64".
inline std::string scalarTypeNameList(const char* separator = " ") {
    std::string out;
    for (const ScalarTypeRow& row : kScalarTypes) out += (out.empty() ? "" : separator) + std::string(row.name);
    return out;
}

size_t scalarSize(ScalarType type);           // 1 for a value outside the enumeration
const char* scalarTypeName(ScalarType type);  // "int8", "uint8", ..., "float64"; "?" outside
// Inverse of scalarTypeName; also takes the C names "uchar", "short", "float", ... (SPEC.md).
bool parseScalarType(const std::string& name, ScalarType* out);

}  // namespace isoplane
