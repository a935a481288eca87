// SPDX-License-Identifier: BSD-3-Clause
// The standard table search order of tablegen/standard_tables.h, with the environment set per case.
#include "tablegen/standard_tables.h"

#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include "tests/test_util.h"

using namespace isoplane;

namespace {

// Sets or unsets an environment variable for one scope, restoring the old value afterwards.
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        const char* old = std::getenv(name);
        had_ = old != nullptr;
        if (had_) old_ = old;
        if (value)
            ::setenv(name, value, 1);
        else
            ::unsetenv(name);
    }
    ~ScopedEnv() {
        if (had_)
            ::setenv(name_.c_str(), old_.c_str(), 1);
        else
            ::unsetenv(name_.c_str());
    }

private:
    std::string name_, old_;
    bool had_ = false;
};

void touch(const std::string& path) { std::ofstream(path) << "x"; }

const std::string kName = standardTableName(3, Method::EdgeCrossings, Scheme::Exact48, 1.0);

std::string dirFor(const std::string& installed) {
    return standardTableDir("", 3, Method::EdgeCrossings, Scheme::Exact48, 1.0, installed);
}

}  // namespace

TEST_CASE("the user's table folder follows XDG_DATA_HOME, else HOME") {
    ScopedEnv home("HOME", "/home/someone");
    {
        ScopedEnv xdg("XDG_DATA_HOME", "/data/xdg");
        CHECK(userTableDir() == "/data/xdg/isoplane/tables");
    }
    {
        ScopedEnv xdg("XDG_DATA_HOME", "relative/xdg");  // invalid by the XDG rules: ignored
        CHECK(userTableDir() == "/home/someone/.local/share/isoplane/tables");
    }
    ScopedEnv xdg("XDG_DATA_HOME", nullptr);
    CHECK(userTableDir() == "/home/someone/.local/share/isoplane/tables");
    ScopedEnv no_home("HOME", nullptr);
    CHECK(userTableDir().empty());
}

TEST_CASE("the installed table folder is share/isoplane/tables beside the executable's bin") {
    const std::string dir = installedTableDir();
    REQUIRE(!dir.empty());
    CHECK(dir.size() > std::string("/share/isoplane/tables").size());
    CHECK(dir.compare(dir.size() - 22, 22, "/share/isoplane/tables") == 0);
    CHECK(dir.find(ISOPLANE_SOURCE_DIR "/tables") == std::string::npos);
}

TEST_CASE("search order: $ISOPLANE_TABLES alone, else the user's folder, then the installed one") {
    isoplane_test::TempDir tmp;
    const std::string user = tmp.file("xdg") + "/isoplane/tables", installed = tmp.file("share");
    ScopedEnv xdg("XDG_DATA_HOME", tmp.file("xdg").c_str());
    {
        ScopedEnv env("ISOPLANE_TABLES", tmp.file("env").c_str());
        CHECK(standardTableSearchPath(installed) == std::vector<std::string>{tmp.file("env")});
        CHECK(dirFor(installed) == tmp.file("env"));
    }
    ScopedEnv env("ISOPLANE_TABLES", "");  // empty counts as unset
    CHECK(standardTableSearchPath(installed) == std::vector<std::string>{user, installed});
    CHECK(standardTableSearchPath("") == std::vector<std::string>{user});
    CHECK(standardTableSearchPath(user) == std::vector<std::string>{user});  // no folder twice

    // Neither has the table: it is to be built in the user's folder.
    CHECK(dirFor(installed) == user);
    // Only the installed folder has it: that one is used.
    ::mkdir(installed.c_str(), 0755);
    touch(installed + "/" + kName);
    CHECK(dirFor(installed) == installed);
    // The user's copy comes first.
    REQUIRE(std::system(("mkdir -p '" + user + "'").c_str()) == 0);
    touch(user + "/" + kName);
    CHECK(dirFor(installed) == user);
    // A folder given (--tables, tables=) is the answer whatever the others hold.
    CHECK(standardTableDir(tmp.file("given"), 3, Method::EdgeCrossings, Scheme::Exact48, 1.0, installed) ==
          tmp.file("given"));
}

TEST_CASE("no folder at all is an error that says what to give") {
    ScopedEnv env("ISOPLANE_TABLES", nullptr);
    ScopedEnv xdg("XDG_DATA_HOME", nullptr);
    ScopedEnv home("HOME", nullptr);
    CHECK_THROWS_WITH(dirFor(""), Catch::Contains("--tables DIR") && Catch::Contains("ISOPLANE_TABLES"));
}
