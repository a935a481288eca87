// SPDX-License-Identifier: BSD-3-Clause
// Agreement on failures and on the command line between isorender-mpi's processes (mpi_agreement.h).
#include "tools/mpi_agreement.h"

#include <chrono>
#include <cstdio>
#include <exception>

#include "tools/cli.h"
#include "tools/mpi_liveness.h"

namespace isoplane {
namespace mpi_tool {

// The collectives outside the compositing, which can wait as long as the slowest process (or
// forever for a stopped one), wait asleep (waitSleeping): the waiting processes then leave their
// cores to the working ones.
void allreduceAsleep(const void* mine, void* result, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm) {
    MPI_Request request;
    MPI_Iallreduce(mine, result, count, type, op, comm, &request);
    waitSleeping(&request);
}

void bcastAsleep(void* data, int count, MPI_Datatype type, MPI_Comm comm) {
    MPI_Request request;
    MPI_Ibcast(data, count, type, 0, comm, &request);
    waitSleeping(&request);
}

namespace {

struct Place {
    int rank = 0, size = 1;
    explicit Place(MPI_Comm comm) {
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &size);
    }
};

}  // namespace

std::string broadcastText(MPI_Comm comm, const std::string& mine) {
    const Place at(comm);
    unsigned long long size = mine.size();
    bcastAsleep(&size, 1, MPI_UNSIGNED_LONG_LONG, comm);
    std::string text = at.rank == 0 ? mine : std::string(size_t(size), '\0');
    if (size > 0) bcastAsleep(&text[0], int(size), MPI_CHAR, comm);
    return text;
}

double agreeOnStep(MPI_Comm comm, const char* program, const char* stage, const std::function<void()>& step) {
    const Place at(comm);
    std::string error;
    try {
        step();
    } catch (const std::exception& e) {
        error = e.what();
        if (error.empty()) error = "unknown error";
    }
    int mine = error.empty() ? at.size : at.rank, first = 0;
    const auto t0 = std::chrono::steady_clock::now();
    allreduceAsleep(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (first == at.size) return waited;
    if (!error.empty())
        std::fprintf(stderr, "%s: rank %d of %d: %s\n", program, at.rank, at.size, error.c_str());
    else
        std::fprintf(stderr, "%s: rank %d of %d: stopping (%s): rank %d failed\n", program, at.rank, at.size, stage,
                     first);
    throw Stop{cli::kExitFailure};
}

namespace {

// The arguments of joined, each ended by a NUL (so that empty ones count too).
std::vector<std::string> splitOnNul(const std::string& joined) {
    std::vector<std::string> out;
    for (size_t start = 0, end; (end = joined.find('\0', start)) != std::string::npos; start = end + 1)
        out.push_back(joined.substr(start, end - start));
    return out;
}

}  // namespace

std::string argumentDifference(const std::vector<std::string>& mine, const std::vector<std::string>& root) {
    size_t i = 0;
    while (i < mine.size() && i < root.size() && mine[i] == root[i]) ++i;
    if (i == mine.size() && i == root.size()) return "";
    auto isOption = [](const std::string& a) { return a.size() >= 2 && a[0] == '-'; };
    const std::vector<std::string>& at = i < mine.size() ? mine : root;
    // The option the differing argument names, or whose value it is.
    size_t first = i;
    if (!isOption(at[i]) && i > 0 && isOption(at[i - 1]) && at[i - 1].find('=') == std::string::npos) first = i - 1;
    // ... and with an option, its value.
    size_t last = i;
    if (isOption(at[i]) && at[i].find('=') == std::string::npos && i + 1 < at.size() && !isOption(at[i + 1])) last = i + 1;
    auto words = [&](const std::vector<std::string>& args) {
        std::string text;
        for (size_t k = first; k <= last && k < args.size(); ++k) text += (text.empty() ? "" : " ") + args[k];
        return text.empty() ? std::string("nothing") : "'" + text + "'";
    };
    const std::string named = isOption(at[first]) ? "option " + at[first].substr(0, at[first].find('='))
                                                  : "argument " + std::to_string(i + 1);
    return "the command line differs from rank 0's at " + named + ": " + words(mine) + " here, " + words(root) +
           " on rank 0; every process must be given the same command line";
}

int checkSameArguments(int argc, char** argv, MPI_Comm comm, const char* program) {
    const Place at(comm);
    std::string joined;
    for (int k = 1; k < argc; ++k) joined += std::string(argv[k]) + std::string(1, '\0');
    const std::string root = broadcastText(comm, joined);
    const std::string difference = argumentDifference(splitOnNul(joined), splitOnNul(root));
    int mine = difference.empty() ? at.size : at.rank, first = at.size;
    allreduceAsleep(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == at.size) return -1;
    if (!difference.empty())
        std::fprintf(stderr, "%s: rank %d of %d: %s\n", program, at.rank, at.size, difference.c_str());
    else
        std::fprintf(stderr, "%s: rank %d of %d: stopping: rank %d was given another command line\n", program,
                     at.rank, at.size, first);
    return cli::kExitUsage;
}

}  // namespace mpi_tool
}  // namespace isoplane
