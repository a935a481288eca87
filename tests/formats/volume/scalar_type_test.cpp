// SPDX-License-Identifier: BSD-3-Clause
// The sample type rows (formats/volume/scalar_type.h): visitScalar hands each enumerator its own
// C++ type, the names round-trip, and the readers of samples built on it (Volume::value,
// sampleRange) read every type.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "formats/volume/scalar_type.h"
#include "formats/volume/volume.h"

using namespace isoplane;

namespace {

// The C++ type of each enumerator, written out apart from the rows.
template <class T>
bool visitsAs(ScalarType type) {
    return visitScalar(type, [](auto tag) { return std::is_same<typename decltype(tag)::type, T>::value; });
}

// A 2 x 2 x 2 volume of `T` holding 0, 1, ..., 6 and then `last`.
template <class T>
double rangeAndLastValue(ScalarType type, T last, double* lo, double* hi, std::vector<T>* samples) {
    *samples = {T(0), T(1), T(2), T(3), T(4), T(5), T(6), last};
    Volume v;
    v.dims = {2, 2, 2};
    v.type = type;
    v.data = samples->data();
    REQUIRE(sampleRange(v, lo, hi));
    return v.value(1, 1, 1);
}

}  // namespace

TEST_CASE("visitScalar passes every enumerator its own C++ type") {
    CHECK(visitsAs<int8_t>(ScalarType::Int8));
    CHECK(visitsAs<uint8_t>(ScalarType::UInt8));
    CHECK(visitsAs<int16_t>(ScalarType::Int16));
    CHECK(visitsAs<uint16_t>(ScalarType::UInt16));
    CHECK(visitsAs<int32_t>(ScalarType::Int32));
    CHECK(visitsAs<uint32_t>(ScalarType::UInt32));
    CHECK(visitsAs<float>(ScalarType::Float32));
    CHECK(visitsAs<double>(ScalarType::Float64));
    CHECK_FALSE(visitsAs<uint8_t>(ScalarType::Int8));
    CHECK_FALSE(visitsAs<float>(ScalarType::Int32));
    CHECK_THROWS_AS(visitScalar(ScalarType(kScalarTypeCount), [](auto) { return 0; }), std::invalid_argument);
}

TEST_CASE("visitScalar returns the callable's value and forwards references") {
    size_t bytes = 0;
    for (const ScalarTypeRow& row : kScalarTypes) {
        visitScalar(row.type, [&](auto tag) { bytes += sizeof(typename decltype(tag)::type); });
        CHECK(visitScalar(row.type, [](auto tag) { return sizeof(typename decltype(tag)::type); }) == row.size);
    }
    CHECK(bytes == 1 + 1 + 2 + 2 + 4 + 4 + 4 + 8);
}

TEST_CASE("every sample type row's names round-trip") {
    std::set<std::string> names;
    for (const ScalarTypeRow& row : kScalarTypes) {
        INFO(row.name);
        CHECK(std::string(scalarTypeName(row.type)) == row.name);
        CHECK(scalarSize(row.type) == row.size);
        ScalarType parsed = ScalarType::Float64;
        REQUIRE(parseScalarType(row.name, &parsed));
        CHECK(parsed == row.type);
        parsed = ScalarType(0xFF);
        REQUIRE(parseScalarType(row.c_name, &parsed));
        CHECK(parsed == row.type);
        CHECK(names.insert(row.name).second);
        CHECK(names.insert(row.c_name).second);
    }
    CHECK(std::string(scalarTypeName(ScalarType::UInt16)) == "uint16");
    CHECK(std::string(scalarTypeName(ScalarType(kScalarTypeCount))) == "?");
    CHECK(scalarSize(ScalarType::Float64) == 8);
    CHECK(scalarTypeNameList() == "int8 uint8 int16 uint16 int32 uint32 float32 float64");
    ScalarType unchanged = ScalarType::UInt8;
    CHECK_FALSE(parseScalarType("float16", &unchanged));
    CHECK(unchanged == ScalarType::UInt8);
}

TEST_CASE("Volume::value and sampleRange read every sample type through its row") {
    double lo = 0, hi = 0;
    std::vector<int8_t> i8;
    CHECK(rangeAndLastValue<int8_t>(ScalarType::Int8, -100, &lo, &hi, &i8) == -100);
    CHECK((lo == -100 && hi == 6));
    std::vector<uint8_t> u8;
    CHECK(rangeAndLastValue<uint8_t>(ScalarType::UInt8, 200, &lo, &hi, &u8) == 200);
    CHECK((lo == 0 && hi == 200));
    std::vector<int16_t> i16;
    CHECK(rangeAndLastValue<int16_t>(ScalarType::Int16, -30000, &lo, &hi, &i16) == -30000);
    CHECK((lo == -30000 && hi == 6));
    std::vector<uint16_t> u16;
    CHECK(rangeAndLastValue<uint16_t>(ScalarType::UInt16, 60000, &lo, &hi, &u16) == 60000);
    CHECK((lo == 0 && hi == 60000));
    std::vector<int32_t> i32;
    CHECK(rangeAndLastValue<int32_t>(ScalarType::Int32, -2000000000, &lo, &hi, &i32) == -2000000000);
    CHECK((lo == -2000000000 && hi == 6));
    std::vector<uint32_t> u32;
    CHECK(rangeAndLastValue<uint32_t>(ScalarType::UInt32, 4000000000u, &lo, &hi, &u32) == 4000000000.0);
    CHECK((lo == 0 && hi == 4000000000.0));
    std::vector<float> f32;
    CHECK(rangeAndLastValue<float>(ScalarType::Float32, 0.25f, &lo, &hi, &f32) == 0.25);
    CHECK((lo == 0 && hi == 6));
    std::vector<double> f64;
    CHECK(rangeAndLastValue<double>(ScalarType::Float64, -1e300, &lo, &hi, &f64) == -1e300);
    CHECK((lo == -1e300 && hi == 6));
}
