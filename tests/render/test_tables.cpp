// In-process generation of the scene tests' tables (see test_tables.h).
#include "tests/render/test_tables.h"

#include <map>
#include <memory>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>

#include "formats/table/table_writer.h"
#include "render/table_locator.h"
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
        const std::string path = standardTablePath(dir, r, method, Scheme::Exact48, level);
        const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
        GeneratedTable t = generateTable(e, method, level, 2);
        std::vector<SectionPayload> sections = tableSections(t);
        writeTableFile(path, t.params, sections, 0);
        slot = std::make_unique<Table>(Table::open(path));
        ::unlink(path.c_str());  // the open table keeps its mapping
        ::rmdir(dir.c_str());
    }
    return *slot;
}

}  // namespace isoplane
