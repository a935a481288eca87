// SPDX-License-Identifier: BSD-3-Clause
// How the processes of isorender-mpi agree (docs/design/distributed.md, "Faults"): on whether a step
// failed anywhere, so that all stop together and none is left in a collective, and on being given
// the same command line. The waits between steps sleep (waitSleeping, mpi_liveness.h), leaving the
// cores to the processes still working.
#pragma once

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace isoplane {
namespace mpi_tool {

// Thrown once every process has agreed to stop; each has printed its line.
struct Stop {
    int status;
};

// MPI_Allreduce and MPI_Bcast (from rank 0) that wait asleep.
void allreduceAsleep(const void* mine, void* result, int count, MPI_Datatype type, MPI_Op op, MPI_Comm comm);
void bcastAsleep(void* data, int count, MPI_Datatype type, MPI_Comm comm);

// Rank 0's text (its length first), on every process.
std::string broadcastText(MPI_Comm comm, const std::string& mine);

// Runs step on every process, then lets all of them learn whether it failed anywhere: on failure
// the failing processes print "PROGRAM: rank R of N: ERROR", the others which process stopped
// them (naming stage), and all throw Stop with exit status 1. Every process must call it at the
// same points, which keeps every collective reachable. Returns how long this process waited for
// the others.
double agreeOnStep(MPI_Comm comm, const char* program, const char* stage, const std::function<void()>& step);

// How this process's arguments differ from rank 0's, naming the option whose name or value
// differs first ("option --iso: '--iso 140' here, '--iso 100' on rank 0"); empty when they are
// the same.
std::string argumentDifference(const std::vector<std::string>& mine, const std::vector<std::string>& root);

// Whether every process was given rank 0's arguments: the processes whose arguments differ say
// how, the others which process stopped them. Usage status 2, or -1 when all agree.
int checkSameArguments(int argc, char** argv, MPI_Comm comm, const char* program);

}  // namespace mpi_tool
}  // namespace isoplane
