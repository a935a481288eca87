// libFuzzer target for the table file reader (formats/table/table_reader.cpp): any bytes must
// give a table or an isoplane::Error, never a crash, a hang or a read past the mapping.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "formats/table/table_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/fuzz_table_reader." + std::to_string(getpid()) + ".iptab";
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const isoplane::Table table = isoplane::Table::open(path, isoplane::Verify::Full);
        const uint8_t v[8] = {0, 1, 0, 1, 1, 0, 1, 0};
        if (table.range() >= 2) (void)table.lookup(v);
    } catch (const isoplane::Error&) {
    }
    return 0;
}
