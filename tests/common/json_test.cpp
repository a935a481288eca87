// SPDX-License-Identifier: BSD-3-Clause
// The JSON writer: escaping, numbers, objects and arrays, checked against a JSON parser.
#include "common/json.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

using namespace isoplane;

TEST_CASE("json: quote escapes what JSON needs and keeps UTF-8") {
    CHECK(json::quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
    CHECK(json::quote("line\nnext\ttab\r") == "\"line\\nnext\\ttab\\r\"");
    CHECK(json::quote(std::string("\x01\x7f", 2)) == "\"\\u0001\\u007f\"");
    CHECK(json::quote("caf\xc3\xa9") == "\"caf\xc3\xa9\"");
    // Not UTF-8: a lone continuation byte, an overlong form, a surrogate, a cut sequence.
    CHECK(json::quote("a\x80z") == "\"a\\ufffdz\"");
    CHECK(json::quote("\xc0\xaf") == "\"\\ufffd\\ufffd\"");
    CHECK(json::quote("\xed\xa0\x80") == "\"\\ufffd\\ufffd\\ufffd\"");
    CHECK(json::quote("\xe2\x82") == "\"\\ufffd\\ufffd\"");
    const std::string nasty = std::string("x\"\\\n\x01\xff\xc3\xa9", 8);
    CHECK(nlohmann::json::parse(json::quote(nasty)).get<std::string>() == "x\"\\\n\x01\xef\xbf\xbd\xc3\xa9");
}

TEST_CASE("json: numbers keep the caller's digits and write non-finite ones as null") {
    CHECK(json::number(0.5, "%.6f") == "0.500000");
    CHECK(json::number(80) == "80");
    CHECK(json::number(NAN) == "null");
    CHECK(json::number(-HUGE_VAL, "%g") == "null");
    CHECK(json::shortestNumber(0.1) == "0.1");
    CHECK(json::shortestNumber(INFINITY) == "null");
    for (double v : {0.1, 1.0 / 3.0, 127.5, 1e-300, 6.02214076e23}) {
        const std::string s = json::shortestNumber(v);
        CHECK(std::strtod(s.c_str(), nullptr) == v);
        CHECK(s.size() <= json::number(v).size());
    }
}

TEST_CASE("json: objects keep the order of their keys and both spacings parse") {
    json::Object spaced;
    spaced.add("s", "t").add("yes", true).add("n", -3).add("u", 18446744073709551615ull).add("x", 0.25, "%.2f");
    CHECK(spaced.text() == "{\"s\": \"t\", \"yes\": true, \"n\": -3, \"u\": 18446744073709551615, \"x\": 0.25}");
    json::Object compact(json::Spacing::Compact);
    compact.add("a", 1).addJson("list", json::array({"1", "\"two\""}, json::Spacing::Compact)).add("nan", NAN);
    CHECK(compact.text() == "{\"a\":1,\"list\":[1,\"two\"],\"nan\":null}");
    const nlohmann::json j = nlohmann::json::parse(compact.text());
    CHECK(j["list"][1] == "two");
    CHECK(j["nan"].is_null());
    CHECK(json::Object().text() == "{}");
    CHECK(json::array({}) == "[]");
    CHECK(json::array({"1", "2"}) == "[1, 2]");
}
