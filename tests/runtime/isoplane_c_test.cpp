// SPDX-License-Identifier: BSD-3-Clause
// The C API (runtime/isoplane_c.h) against the C++ one it wraps: the same answers for many
// tuples, one at a time and in batches, errors as text instead of exceptions, and the table
// cache's settings and messages.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "runtime/isoplane.h"
#include "runtime/isoplane_c.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::string writeTable(const isoplane_test::TempDir& dir, int r, Method m, Scheme s) {
    const std::string path = dir.file(standardTableName(r, m, s, midpointLevel(r)));
    generateTableFile(path, s, r, m, midpointLevel(r), 3, 2);
    return path;
}

void requireSame(const LookupResult& want, const isoplane_lookup_result& got) {
    REQUIRE(got.area == want.plane.area);
    for (int k = 0; k < 3; ++k) REQUIRE(got.normal[k] == want.plane.normal[k]);
    REQUIRE(got.residual == want.residual);
    REQUIRE(got.flags == want.flags);
    REQUIRE(got.entry == want.entry);
}

std::vector<uint8_t> randomTuples(size_t n, int r, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> value(0, r - 1);
    std::vector<uint8_t> tuples(8 * n);
    for (uint8_t& v : tuples) v = uint8_t(value(rng));
    return tuples;
}

}  // namespace

TEST_CASE("C look-ups equal Table::lookupFull, single and batched, for every scheme") {
    isoplane_test::TempDir dir;
    struct Case {
        int r;
        Method method;
        Scheme scheme;
    };
    const Case cases[] = {{4, Method::EdgeCrossings, Scheme::Full},  {5, Method::AllVoxels, Scheme::Paper},
                          {6, Method::SansClamped, Scheme::Exact48}, {4, Method::EdgeCrossings, Scheme::Exact96},
                          {8, Method::EdgeCrossings, Scheme::Exact48}};
    for (const Case& c : cases) {
        INFO("r " << c.r << " " << methodName(c.method) << " " << schemeName(c.scheme));
        const std::string path = writeTable(dir, c.r, c.method, c.scheme);
        const Table table = Table::open(path);
        for (isoplane_verify verify : {ISOPLANE_VERIFY_FULL, ISOPLANE_VERIFY_STRUCTURE}) {
            for (isoplane_load load : {ISOPLANE_LOAD_MAP, ISOPLANE_LOAD_READ}) {
                isoplane_table* t = isoplane_table_open(path.c_str(), verify, load);
                REQUIRE(t != nullptr);

                isoplane_table_info info;
                std::memset(&info, 0xff, sizeof info);
                REQUIRE(isoplane_table_get_info(t, &info) == 0);
                REQUIRE(info.r == c.r);
                REQUIRE(info.level == table.info().level);
                REQUIRE(info.method == int(c.method));
                REQUIRE(info.scheme == int(c.scheme));
                REQUIRE(info.entries == table.info().entries);
                REQUIRE(info.index_entries == table.info().index_entries);
                REQUIRE(info.scene_subset == 0);
                REQUIRE(std::string(info.method_name) == methodName(c.method));
                REQUIRE(std::string(info.scheme_name) == schemeName(c.scheme));
                REQUIRE(std::string(info.generator) == table.info().generator);

                // 1000 tuples is not a multiple of the batch's internal block.
                const size_t n = 1000;
                const std::vector<uint8_t> tuples = randomTuples(n, c.r, uint32_t(c.r * 131 + int(c.scheme)));
                std::vector<isoplane_lookup_result> batch(n);
                REQUIRE(isoplane_table_lookup_batch(t, tuples.data(), n, batch.data()) == 0);
                for (size_t i = 0; i < n; ++i) {
                    const LookupResult want = table.lookupFull(&tuples[8 * i]);
                    isoplane_lookup_result one;
                    REQUIRE(isoplane_table_lookup(t, &tuples[8 * i], &one) == 0);
                    requireSame(want, one);
                    requireSame(want, batch[i]);
                }
                isoplane_table_close(t);
            }
        }
    }
}

TEST_CASE("C errors come back as -1 or NULL with a thread-local message") {
    isoplane_test::TempDir dir;
    const std::string path = writeTable(dir, 4, Method::EdgeCrossings, Scheme::Exact48);

    const std::string missing = dir.file("no-such-table.iptab");
    REQUIRE(isoplane_table_open(missing.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP) == nullptr);
    REQUIRE(std::string(isoplane_last_error()).find("no-such-table.iptab") != std::string::npos);

    const std::string garbage = dir.file("garbage.iptab");
    isoplane_test::writeBytes(garbage, std::vector<unsigned char>(300, 7));
    REQUIRE(isoplane_table_open(garbage.c_str(), ISOPLANE_VERIFY_STRUCTURE, ISOPLANE_LOAD_READ) == nullptr);
    REQUIRE(std::string(isoplane_last_error()).find("garbage.iptab") != std::string::npos);

    REQUIRE(isoplane_table_open(nullptr, ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP) == nullptr);
    REQUIRE(isoplane_table_open(path.c_str(), isoplane_verify(7), ISOPLANE_LOAD_MAP) == nullptr);
    REQUIRE(std::string(isoplane_last_error()).find("verify") != std::string::npos);

    isoplane_table* t = isoplane_table_open(path.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP);
    REQUIRE(t != nullptr);
    isoplane_lookup_result out;
    const uint8_t bad[8] = {0, 1, 2, 3, 4, 0, 0, 0};  // 4 is outside 0..3
    REQUIRE(isoplane_table_lookup(t, bad, &out) == -1);
    REQUIRE(std::string(isoplane_last_error()).find("outside 0..3") != std::string::npos);

    std::vector<uint8_t> tuples = randomTuples(300, 4, 5);
    tuples[8 * 270 + 6] = 9;
    std::vector<isoplane_lookup_result> results(300);
    std::memset(results.data(), 0, results.size() * sizeof results[0]);
    REQUIRE(isoplane_table_lookup_batch(t, tuples.data(), 300, results.data()) == -1);
    REQUIRE(std::string(isoplane_last_error()).find("tuple 270") != std::string::npos);
    REQUIRE(results[0].area == 0);  // nothing written
    REQUIRE(isoplane_table_lookup_batch(t, nullptr, 0, nullptr) == 0);
    REQUIRE(isoplane_table_get_info(nullptr, nullptr) == -1);

    // Another thread's failure leaves this thread's message alone, and its own starts empty.
    const std::string mine = isoplane_last_error();
    std::string theirs_before, theirs_after;
    std::thread other([&] {
        theirs_before = isoplane_last_error();
        (void)isoplane_table_open("/nonexistent/other.iptab", ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP);
        theirs_after = isoplane_last_error();
    });
    other.join();
    REQUIRE(theirs_before.empty());
    REQUIRE(theirs_after.find("other.iptab") != std::string::npos);
    REQUIRE(std::string(isoplane_last_error()) == mine);

    isoplane_table_close(t);
    isoplane_table_close(nullptr);
}

TEST_CASE("versions: the macros, isoplane::version() and isoplane_version() agree") {
    const std::string expected = std::to_string(ISOPLANE_VERSION_MAJOR) + "." + std::to_string(ISOPLANE_VERSION_MINOR) +
                                 "." + std::to_string(ISOPLANE_VERSION_PATCH);
    REQUIRE(expected == ISOPLANE_VERSION_STRING);
    REQUIRE(std::string(isoplane::version()) == expected);
    REQUIRE(std::string(isoplane_version()) == expected);
}

TEST_CASE("C entry errors: NULL and no columns for a table without them") {
    isoplane_test::TempDir dir;
    const std::string path = writeTable(dir, 3, Method::EdgeCrossings, Scheme::Exact48);
    isoplane_table* t = isoplane_table_open(path.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP);
    REQUIRE(t);
    size_t columns = 99;
    CHECK(isoplane_table_entry_errors(t, &columns) == nullptr);
    CHECK(columns == 0);
    isoplane_table_close(t);
    columns = 99;
    CHECK(isoplane_table_entry_errors(nullptr, &columns) == nullptr);
    CHECK(columns == 0);
    // Tables with the section: tests/runtime/reference_reader_test.py compares their rows.
}

TEST_CASE("C sets the table cache in place of the environment and tells why it refused one") {
    isoplane_test::TempDir dir;
    // r = 6 decodes to 1.3 MB, above the size the cache keeps.
    const std::string table = writeTable(dir, 6, Method::EdgeCrossings, Scheme::Exact48);
    setenv("ISOPLANE_CACHE_DIR", dir.file("from-environment").c_str(), 1);
    unsetenv("ISOPLANE_TABLE_CACHE");
    struct stat st {};

    CHECK(isoplane_set_table_cache(1, "relative/cache", 0) == -1);
    CHECK_THAT(isoplane_last_error(), Catch::Contains("'relative/cache' is a relative path"));

    REQUIRE(isoplane_set_table_cache(0, nullptr, 0) == 0);
    isoplane_table* t = isoplane_table_open(table.c_str(), ISOPLANE_VERIFY_STRUCTURE, ISOPLANE_LOAD_READ);
    REQUIRE(t);
    CHECK(std::string(isoplane_table_cache_message(t)).empty());
    isoplane_table_close(t);
    CHECK(::stat(dir.file("from-environment").c_str(), &st) != 0);  // off: nothing written

    const std::string folder = dir.file("from-c");
    REQUIRE(isoplane_set_table_cache(1, folder.c_str(), 0) == 0);
    for (int open = 0; open < 2; ++open) {
        t = isoplane_table_open(table.c_str(), ISOPLANE_VERIFY_STRUCTURE, ISOPLANE_LOAD_READ);
        REQUIRE(t);
        isoplane_table_close(t);
    }
    CHECK(::stat(folder.c_str(), &st) == 0);
    CHECK((st.st_mode & 0777) == 0700);
    CHECK(::stat(dir.file("from-environment").c_str(), &st) != 0);

    REQUIRE(chmod(folder.c_str(), 0777) == 0);
    t = isoplane_table_open(table.c_str(), ISOPLANE_VERIFY_STRUCTURE, ISOPLANE_LOAD_MAP);
    REQUIRE(t);
    CHECK_THAT(isoplane_table_cache_message(t), Catch::Contains("is writable by its group or by others (mode 0777)"));
    isoplane_table_close(t);
    isoplane_reset_table_cache();
}

TEST_CASE("a C caller under a file size limit gets its table, not SIGXFSZ, and no temporary stays") {
    isoplane_test::TempDir dir;
    const std::string table = writeTable(dir, 6, Method::EdgeCrossings, Scheme::Exact48);
    const std::string folder = dir.file("cache");
    setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
    unsetenv("ISOPLANE_TABLE_CACHE");
    const int status = isoplane_test::inChild([&] {
        // A C program's default disposition (writing the test's table installed a handler).
        signal(SIGXFSZ, SIG_DFL);
        const rlimit limit{256 * 1024, 256 * 1024};
        if (setrlimit(RLIMIT_FSIZE, &limit) != 0) return 3;
        isoplane_table* t = isoplane_table_open(table.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_MAP);
        if (!t) return 4;
        const uint8_t v[8] = {0, 1, 2, 3, 4, 5, 0, 1};
        isoplane_lookup_result got;
        const int ok = isoplane_table_lookup(t, v, &got);
        isoplane_table_close(t);
        return ok == 0 ? 0 : 5;
    });
    CHECK(status == 0);
    CHECK(isoplane_test::runCommand("find '" + folder + "' -name '*.tmp*' | grep -q .").status != 0);
}

TEST_CASE("a batch whose size overflows is refused before any tuple is read") {
    isoplane_test::TempDir dir;
    const std::string path = writeTable(dir, 3, Method::EdgeCrossings, Scheme::Exact48);
    isoplane_table* t = isoplane_table_open(path.c_str(), ISOPLANE_VERIFY_FULL, ISOPLANE_LOAD_READ);
    REQUIRE(t != nullptr);
    // Every value 0 (in range): a range check over fewer tuples than the look-ups read passes.
    std::vector<uint8_t> tuples(64, 0);
    std::vector<isoplane_lookup_result> out(8);
    const size_t max = ~size_t(0);
    // n * 8 wraps to 8, 0 and 64; n results wrap too; n * 24 > PTRDIFF_MAX.
    for (size_t n : {max / 8 + 2, max / 8 + 1, (max / 8 + 1) + 8, max, size_t(PTRDIFF_MAX) / 8 + 1,
                     size_t(PTRDIFF_MAX) / sizeof(isoplane_lookup_result) + 1}) {
        INFO("n = " << n);
        CHECK(isoplane_table_lookup_batch(t, tuples.data(), n, out.data()) == -1);
        CHECK_THAT(std::string(isoplane_last_error()), Catch::Contains("cannot be held in memory"));
        CHECK_THAT(std::string(isoplane_last_error()), Catch::Contains(std::to_string(n)));
    }
    // The largest sizes that fit still work for a real buffer.
    REQUIRE(isoplane_table_lookup_batch(t, tuples.data(), 8, out.data()) == 0);
    isoplane_table_close(t);
}

TEST_CASE("C: a FIFO or a folder as the table is refused at once, not waited on") {
    isoplane_test::TempDir dir;
    const std::string fifo = dir.file("t.iptab");
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    // Without a writer, a blocking open of the FIFO would never return: the alarm ends the test
    // process (a failure) instead of letting it hang.
    alarm(30);
    for (isoplane_load load : {ISOPLANE_LOAD_MAP, ISOPLANE_LOAD_READ}) {
        REQUIRE(isoplane_table_open(fifo.c_str(), ISOPLANE_VERIFY_STRUCTURE, load) == nullptr);
        CHECK_THAT(std::string(isoplane_last_error()), Catch::Contains("t.iptab: not a regular file (a FIFO)"));
    }
    REQUIRE(isoplane_table_open(dir.path().c_str(), ISOPLANE_VERIFY_STRUCTURE, ISOPLANE_LOAD_MAP) == nullptr);
    CHECK_THAT(std::string(isoplane_last_error()), Catch::Contains("not a regular file (a folder)"));
    alarm(0);
}
