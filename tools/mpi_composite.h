// Sort-last compositing of the partial images of a distributed render across MPI processes, by
// direct send (docs/distributed.md): the image is cut into one band of rows per process; every
// process sends each band's owner the pixel changes it recorded there (render/partial_image.h);
// the owner replays them onto an empty band, process by process in visibility order; the root
// gathers the bands.
//
// Why direct send and not binary swap. Binary swap halves the image between pairs of processes in
// log2(N) rounds and needs an operator that combines two partial images into one of the same kind.
// Neither renderer operator does that exactly (partial_image.h); what combines exactly is a
// replay, in visibility order, of the parts' recorded changes, which direct send does in one
// exchange with every change sent once. Binary swap would forward the merged records of each
// round again (about log2(N) / 2 times as many bytes) for no gain in exactness.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "formats/image/image.h"
#include "render/partial_image.h"

namespace isoplane {

struct CompositeResult {
    Image image;                   // the root's: the whole composited image (empty elsewhere)
    std::vector<uint16_t> masks;   // the root's, coverage mode: every pixel's sub-sample mask
    uint64_t events_sent = 0, bytes_sent = 0, bytes_received = 0;  // this process's, itself included
    double bucket_s = 0, exchange_s = 0, replay_s = 0, gather_s = 0;
};

// The first row of band t of n bands of an image `height` rows high.
inline int bandRow(int height, int n, int t) { return int(int64_t(height) * t / n); }

// Collective over comm (every process calls it with the same mode, order and size). events: this
// process's recorded changes, one list per render band, each list in the order made; released as
// they are sent. order: the ranks of comm front to back along the view direction. Throws
// isoplane::Error when a band's changes exceed what one MPI message can count; MPI's own failures
// abort the job (MPI_ERRORS_ARE_FATAL).
CompositeResult compositeDirectSend(MPI_Comm comm, CompositeMode mode, std::vector<std::vector<PixelEvent>>& events,
                                    const std::vector<int>& order, int width, int height, int root = 0);

}  // namespace isoplane
