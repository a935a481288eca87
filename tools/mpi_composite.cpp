// Direct-send compositing of recorded pixel changes (mpi_composite.h).
#include "tools/mpi_composite.h"

#include <chrono>
#include <climits>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int checkedCount(uint64_t n, const char* what) {
    if (n > uint64_t(INT_MAX))
        throw Error(std::string("compositing: ") + what + " exceed one MPI message (" + std::to_string(n) +
                    "); use more processes");
    return int(n);
}

// Whether every process's counts fit an MPI count; every process learns it, so that all throw or
// none does and no process is left waiting in the next collective.
void agreeCountsFit(MPI_Comm comm, uint64_t largest, const char* what) {
    int fits = largest <= uint64_t(INT_MAX), all = 0;
    MPI_Allreduce(&fits, &all, 1, MPI_INT, MPI_MIN, comm);
    if (!all) throw Error(std::string("compositing: ") + what + " exceed one MPI message on some process; use more processes");
}

}  // namespace

CompositeResult compositeDirectSend(MPI_Comm comm, CompositeMode mode, std::vector<std::vector<PixelEvent>>& events,
                                    const std::vector<int>& order, int width, int height, int root) {
    using Clock = std::chrono::steady_clock;
    int rank = 0, n = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &n);
    CompositeResult out;
    const size_t W = size_t(width);

    // Which band each image row belongs to, and this process's changes grouped by band, each
    // group keeping the order the changes were made in (a pixel's changes are in one render band).
    auto t0 = Clock::now();
    std::vector<int> band_of_row(static_cast<size_t>(height));
    for (int t = 0; t < n; ++t)
        for (int row = bandRow(height, n, t); row < bandRow(height, n, t + 1); ++row) band_of_row[size_t(row)] = t;
    std::vector<uint64_t> count(static_cast<size_t>(n), 0);
    for (const std::vector<PixelEvent>& list : events)
        for (const PixelEvent& e : list) ++count[size_t(band_of_row[e.pixel / W])];
    std::vector<int> send_count(static_cast<size_t>(n)), send_displ(static_cast<size_t>(n));
    uint64_t total = 0;
    for (uint64_t c : count) total += c;
    agreeCountsFit(comm, total, "the changes sent");
    total = 0;
    for (int t = 0; t < n; ++t) {
        send_count[size_t(t)] = checkedCount(count[size_t(t)], "the changes sent to one process");
        send_displ[size_t(t)] = checkedCount(total, "the changes sent");
        total += count[size_t(t)];
    }
    std::vector<PixelEvent> send(total);
    std::vector<uint64_t> at(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) at[size_t(t)] = uint64_t(send_displ[size_t(t)]);
    for (std::vector<PixelEvent>& list : events) {
        for (const PixelEvent& e : list) send[at[size_t(band_of_row[e.pixel / W])]++] = e;
        std::vector<PixelEvent>().swap(list);
    }
    out.events_sent = total;
    out.bytes_sent = total * sizeof(PixelEvent);
    out.bucket_s = secondsSince(t0);

    // One exchange: every process sends each band owner its changes there.
    t0 = Clock::now();
    MPI_Datatype event_type;
    MPI_Type_contiguous(int(sizeof(PixelEvent)), MPI_BYTE, &event_type);
    MPI_Type_commit(&event_type);
    std::vector<int> recv_count(static_cast<size_t>(n)), recv_displ(static_cast<size_t>(n));
    MPI_Alltoall(send_count.data(), 1, MPI_INT, recv_count.data(), 1, MPI_INT, comm);
    uint64_t received = 0;
    for (int s = 0; s < n; ++s) received += uint64_t(recv_count[size_t(s)]);
    agreeCountsFit(comm, received, "the changes received");
    received = 0;
    for (int s = 0; s < n; ++s) {
        recv_displ[size_t(s)] = int(received);
        received += uint64_t(recv_count[size_t(s)]);
    }
    std::vector<PixelEvent> recv(received);
    MPI_Alltoallv(send.data(), send_count.data(), send_displ.data(), event_type, recv.data(), recv_count.data(),
                  recv_displ.data(), event_type, comm);
    MPI_Type_free(&event_type);
    std::vector<PixelEvent>().swap(send);
    out.bytes_received = received * sizeof(PixelEvent);
    out.exchange_s = secondsSince(t0);

    // This band: every process's changes replayed front to back onto empty pixels.
    t0 = Clock::now();
    const int row0 = bandRow(height, n, rank), row1 = bandRow(height, n, rank + 1);
    const size_t first = size_t(row0) * W, pixels = size_t(row1 - row0) * W;
    std::vector<float> rgba(4 * pixels, 0.0f);
    std::vector<uint16_t> masks(mode == CompositeMode::Coverage ? pixels : 0, 0);
    for (int src : order)
        replayEvents(mode, recv.data() + recv_displ[size_t(src)], size_t(recv_count[size_t(src)]), first, pixels,
                     rgba.data(), masks.data());
    std::vector<PixelEvent>().swap(recv);
    out.replay_s = secondsSince(t0);

    // The bands to the root, whole pixels (4 floats) and masks.
    t0 = Clock::now();
    std::vector<int> band_pixels(static_cast<size_t>(n)), band_displ(static_cast<size_t>(n));
    for (int t = 0; t < n; ++t) {
        band_pixels[size_t(t)] = checkedCount(uint64_t(bandRow(height, n, t + 1) - bandRow(height, n, t)) * W,
                                              "the pixels of one band");
        band_displ[size_t(t)] = checkedCount(uint64_t(bandRow(height, n, t)) * W, "the pixels of the image");
    }
    MPI_Datatype pixel_type;
    MPI_Type_contiguous(4, MPI_FLOAT, &pixel_type);
    MPI_Type_commit(&pixel_type);
    if (rank == root) {
        out.image = Image(width, height);
        if (mode == CompositeMode::Coverage) out.masks.assign(W * size_t(height), 0);
    }
    MPI_Gatherv(rgba.data(), int(pixels), pixel_type, rank == root ? out.image.rgba.data() : nullptr,
                band_pixels.data(), band_displ.data(), pixel_type, root, comm);
    MPI_Type_free(&pixel_type);
    if (mode == CompositeMode::Coverage)
        MPI_Gatherv(masks.data(), int(pixels), MPI_UINT16_T, rank == root ? out.masks.data() : nullptr,
                    band_pixels.data(), band_displ.data(), MPI_UINT16_T, root, comm);
    out.gather_s = secondsSince(t0);
    return out;
}

}  // namespace isoplane
