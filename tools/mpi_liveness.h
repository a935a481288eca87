// SPDX-License-Identifier: BSD-3-Clause
// Liveness of the processes of an MPI job (docs/design/distributed.md, "Faults"). A process that cannot
// run (stopped by SIGSTOP, frozen by a debugger, its node unreachable) neither fails nor exits,
// so neither the agreement on failures nor mpirun notices it, and the others wait in a collective
// for it until the watchdog's --timeout. So each process has a thread of its own that sends its
// successor in a ring (rank + 1 mod N) a small message every period and watches its
// predecessor's: a process that works long, or waits, keeps beating, and only one whose threads
// do not run at all falls silent. The silence of the predecessor for longer than the deadline
// calls on_silence, which ends the job.
#pragma once

#include <mpi.h>

#include <atomic>
#include <functional>
#include <thread>

namespace isoplane {

class Heartbeat {
public:
    // Collective over comm, which it duplicates for its messages; needs MPI_THREAD_MULTIPLE (the
    // thread calls MPI beside the caller's). With one process there is nobody to watch and no
    // thread. deadline_s 0: never call on_silence. on_silence(rank, silent_s) runs on the
    // heartbeat's thread and must not return (MPI_Abort).
    Heartbeat(MPI_Comm comm, double period_s, double deadline_s, std::function<void(int rank, double silent_s)> on_silence);
    ~Heartbeat() { stop(); }
    Heartbeat(const Heartbeat&) = delete;
    Heartbeat& operator=(const Heartbeat&) = delete;

    void setDeadline(double seconds) { deadline_s_ = seconds; }
    // Collective: every process calls it once, before MPI_Finalize. Each thread sends a last
    // message saying it is done, so that its successor stops watching it, and ends once its
    // predecessor's last message has arrived; until then the predecessor stays watched.
    void stop();

private:
    void run();

    MPI_Comm comm_ = MPI_COMM_NULL;
    int successor_ = 0, predecessor_ = 0;
    double period_s_;
    std::atomic<double> deadline_s_;
    std::atomic<bool> stopping_{false};
    std::function<void(int, double)> on_silence_;
    std::thread thread_;
};

// MPI_Wait that sleeps between tests, from 20 us growing to max_sleep_us, so that a process
// waiting for slower ones leaves its core to them instead of spinning on it (Open MPI's own waits
// poll, or yield, without sleeping). For waits at the steps' boundaries, where the latency of one
// sleep is nothing beside the work waited for.
void waitSleeping(MPI_Request* request, int max_sleep_us = 2000);

}  // namespace isoplane
