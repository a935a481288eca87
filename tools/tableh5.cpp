// tableh5: HDF5 export and import of isoplane tables (formats/table/table_hdf5.h).
#include <cstdio>
#include <cstring>
#include <string>

#include "formats/table/table_hdf5.h"
#include "runtime/isoplane.h"
#include "tools/cli_args.h"
#include "runtime/mapped_files.h"

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableh5");
    const char* usage =
        "usage: tableh5 export TABLE.iptab OUT.h5\n"
        "       tableh5 import IN.h5 OUT.iptab [--zstd-level N | --uncompressed]\n";
    try {
        if (argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
            std::fputs(usage, stdout);
            return 0;
        }
        if (argc == 4 && !std::strcmp(argv[1], "export")) {
            isoplane::exportTableHdf5(argv[2], argv[3]);
            return 0;
        }
        if (argc >= 4 && !std::strcmp(argv[1], "import")) {
            int level = 3;
            for (int i = 4; i < argc; ++i) {
                const std::string arg = argv[i];
                if (arg == "--uncompressed") level = 0;
                else if (arg == "--zstd-level") level = isoplane::cli::parseInt(arg, isoplane::cli::value(argc, argv, i));
                else throw isoplane::Error("unknown argument '" + arg + "'");
            }
            isoplane::importTableHdf5(argv[2], argv[3], level);
            return 0;
        }
        std::fputs(usage, stderr);
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tableh5: %s\n", e.what());
        return 1;
    }
}
