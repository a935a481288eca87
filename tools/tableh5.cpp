// tableh5: HDF5 export and import of isoplane tables (formats/table/table_hdf5.h).
#include <cstdio>
#include <cstring>
#include <string>

#include "formats/table/table_hdf5.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/output_paths.h"

namespace {

using namespace isoplane;

const char* kSynopsis =
    "tableh5 export TABLE.iptab OUT.h5\n"
    "tableh5 import IN.h5 OUT.iptab [--zstd-level N | --uncompressed]";

int run(int argc, char** argv) {
    const std::string command = argc >= 2 ? argv[1] : "";
    std::string in, out;
    int level = 3;
    cli::Parser p("tableh5", kSynopsis, "Writes a table file as HDF5 (export) or an HDF5 table as a table file (import).");
    p.epilog("import also takes --zstd-level N (zstd level of every section, 1..19, default 3) and\n"
             "--uncompressed (the sections stored raw).");
    if (command == "export" || command == "import") {
        p.positional(command == "export" ? "TABLE.iptab" : "IN.h5", &in)
            .positional(command == "export" ? "OUT.h5" : "OUT.iptab", &out);
    }
    if (command == "import") {
        p.integer("--zstd-level", "N", "zstd level of every section, 1..19 (default 3)", &level, 1, 19)
            .action("--uncompressed", "store the sections raw", [&level] { level = 0; });
    }
    if (!p.parse(argc, argv, command == "export" || command == "import" ? 2 : 1)) return 0;
    if (command == "export" || command == "import")
        cli::refuseOutputsOverInputs({{in, command == "export" ? "TABLE.iptab" : "IN.h5"}},
                                     {{out, command == "export" ? "OUT.h5" : "OUT.iptab"}});
    if (command == "export") exportTableHdf5(in, out);
    else if (command == "import") importTableHdf5(in, out, level);
    else throw cli::UsageError(command.empty() ? "no command given (export or import)" : "unknown command '" + command + "'");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableh5");
    return isoplane::cli::runTool("tableh5", argc, argv, run);
}
