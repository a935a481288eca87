// SPDX-License-Identifier: BSD-3-Clause
// In-process generation of the scene tests' tables (see test_tables.h).
#include "tests/render/test_tables.h"

#include <map>
#include <memory>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>

#include "tablegen/generate.h"

namespace isoplane {

const Table& testTable(int r, Method method) {
    static std::mutex mutex;
    static std::map<std::pair<int, int>, std::unique_ptr<Table>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[{r, int(method)}];
    if (!slot) {
        const std::string dir = "render-test-tables-" + std::to_string(::getpid());
        ::mkdir(dir.c_str(), 0755);
        const double level = midpointLevel(r);
        const std::string path = dir + "/" + standardTableName(r, method, Scheme::Exact48, level);
        generateTableFile(path, Scheme::Exact48, r, method, level, 0, 2);
        slot = std::make_unique<Table>(Table::open(path));
        ::unlink(path.c_str());  // the open table keeps its mapping
        ::rmdir(dir.c_str());
    }
    return *slot;
}

}  // namespace isoplane
