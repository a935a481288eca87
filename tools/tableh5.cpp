// SPDX-License-Identifier: BSD-3-Clause
// tableh5: HDF5 export and import of isoplane tables (formats/table/table_hdf5.h).
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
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

// libhdf5 1.10 itself dies by SIGSEGV, or reads past its own buffers, on some crafted files
// (docs/design/hostile-inputs.md), before isoplane sees any data. The import therefore runs in a child
// process (this tool has no other threads, so the fork is safe): a death there becomes a message
// and exit status 1, and the child's temporary table is removed. The child reports its own errors.
constexpr int kImportSeconds = 30;

int importIsolated(const std::string& in, const std::string& out, int level) {
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child < 0) {  // no processes left: import here, as without isolation
        importTableHdf5(in, out, level);
        return 0;
    }
    if (child == 0) {
        int status = 0;
        try {
            importTableHdf5(in, out, level);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "tableh5: %s\n", e.what());
            status = cli::kExitFailure;
        }
        std::fflush(nullptr);
        _exit(status);  // no atexit handlers: libhdf5's would run in the child too
    }
    // libhdf5 also loops forever on some (reading a string attribute from a corrupt global heap);
    // the largest standard table imports in 1.5 s, so 30 s ends only such a loop.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kImportSeconds);
    int status = 0;
    pid_t done = 0;
    while ((done = waitpid(child, &status, WNOHANG)) == 0 || (done < 0 && errno == EINTR)) {
        if (std::chrono::steady_clock::now() > deadline) {
            kill(child, SIGKILL);
            while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
            }
            std::remove((out + ".import." + std::to_string(child)).c_str());
            throw Error(in + ": the HDF5 library did not finish reading it in " + std::to_string(kImportSeconds) +
                        " s: the file is malformed");
        }
        usleep(10000);
    }
    if (WIFSIGNALED(status)) {
        std::remove((out + ".import." + std::to_string(child)).c_str());
        throw Error(in + ": made the HDF5 library crash while reading it (" + strsignal(WTERMSIG(status)) +
                    "): the file is malformed");
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : cli::kExitFailure;
}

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
    else if (command == "import") return importIsolated(in, out, level);
    else throw cli::UsageError(command.empty() ? "no command given (export or import)" : "unknown command '" + command + "'");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tableh5");
    return isoplane::cli::runTool("tableh5", argc, argv, run);
}
