// SPDX-License-Identifier: BSD-3-Clause
// The ring of heartbeats and the sleeping wait (mpi_liveness.h).
#include "tools/mpi_liveness.h"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <chrono>

namespace isoplane {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kTag = 1;
constexpr int kBeat = 0, kDone = 1;  // the message: alive, or done and no longer to be watched

void sleepMicroseconds(long us) {
    timespec ts{us / 1000000, (us % 1000000) * 1000};
    nanosleep(&ts, nullptr);
}

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

Heartbeat::Heartbeat(MPI_Comm comm, double period_s, double deadline_s, std::function<void(int, double)> on_silence)
    : period_s_(period_s), deadline_s_(deadline_s), on_silence_(std::move(on_silence)) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    if (size < 2) return;
    MPI_Request request;
    MPI_Comm_idup(comm, &comm_, &request);
    waitSleeping(&request);
    successor_ = (rank + 1) % size, predecessor_ = (rank + size - 1) % size;
    thread_ = std::thread([this] { run(); });
}

void Heartbeat::stop() {
    stopping_ = true;
    if (thread_.joinable()) thread_.join();
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
    comm_ = MPI_COMM_NULL;
}

// One loop of tests and sleeps: receive what the predecessor sent, send a beat when it is due
// (only once the last send has completed, so that a successor that does not receive costs no
// more than one message), and once stopping, the last message.
void Heartbeat::run() {
    pthread_setname_np(pthread_self(), "heartbeat");  // how a test finds that the ring is up
    int received = kBeat, sent = kBeat;
    MPI_Request recv = MPI_REQUEST_NULL, send = MPI_REQUEST_NULL;
    MPI_Irecv(&received, 1, MPI_INT, predecessor_, kTag, comm_, &recv);
    Clock::time_point heard = Clock::now(), beat = heard - std::chrono::hours(1);
    bool predecessor_done = false, done_sent = false;
    while (!(predecessor_done && done_sent)) {
        for (int arrived = 1; !predecessor_done && arrived;) {
            MPI_Test(&recv, &arrived, MPI_STATUS_IGNORE);
            if (!arrived) break;
            heard = Clock::now();
            if (received == kDone) predecessor_done = true;
            else MPI_Irecv(&received, 1, MPI_INT, predecessor_, kTag, comm_, &recv);
        }
        int idle = 1;
        if (send != MPI_REQUEST_NULL) MPI_Test(&send, &idle, MPI_STATUS_IGNORE);
        if (idle && !done_sent && (stopping_ || since(beat) >= period_s_)) {
            sent = stopping_ ? kDone : kBeat;
            done_sent = sent == kDone;
            MPI_Isend(&sent, 1, MPI_INT, successor_, kTag, comm_, &send);
            beat = Clock::now();
        }
        const double deadline = deadline_s_;
        if (!predecessor_done && deadline > 0 && since(heard) > deadline) on_silence_(predecessor_, since(heard));
        sleepMicroseconds(stopping_ ? 200 : 50000);  // rare wake-ups: they preempt working processes
    }
    MPI_Wait(&send, MPI_STATUS_IGNORE);  // the successor receives until it has the last message
}

void waitSleeping(MPI_Request* request, int max_sleep_us) {
    long sleep_us = 20;
    for (int done = 0;;) {
        MPI_Test(request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        sleepMicroseconds(sleep_us);
        sleep_us = std::min<long>(2 * sleep_us, max_sleep_us);
    }
}

}  // namespace isoplane
