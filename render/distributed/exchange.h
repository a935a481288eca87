// SPDX-License-Identifier: BSD-3-Clause
// What the tile compositor (tile_compositor.h) asks of the processes' transport: a handful of
// collectives over the parts of one distributed render. The MPI exchange (mpi_exchange.h, built
// where MPI is found) maps each onto one MPI call; the thread exchange (thread_exchange.h) runs N
// parts in one process, for tests and for machines without MPI. Every member is collective: every
// part calls it, in the same sequence, with the same counts where a count is said to be shared.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/partial_image.h"

namespace isoplane {

// A block of bytes one part sends to the root, or the root receives from a part into the pieces
// [unit * first, unit * (first + count)) of its buffer, in order (one row run of pixels each).
struct PixelPiece {
    size_t first, count;
};
struct PixelTransfer {
    int peer;        // the receiver (a sender's transfer) or the sender (the root's)
    int tag;         // tells a part's transfers apart: the root matches a sender's of the same tag
    uint8_t* data;   // the sender's bytes, or the base of the root's buffer
    size_t bytes;    // the sender's byte count (the root's: unit times the pieces' counts)
    size_t unit;     // the root's: bytes a pixel
    const std::vector<PixelPiece>* pieces;  // the root's: where the bytes go
};

class PartExchange {
public:
    virtual ~PartExchange() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    // all[k * words ..] = part k's mine[0..words), words shared.
    virtual void allGather(const uint64_t* mine, size_t words, uint64_t* all) = 0;
    // Whether mine holds on every part.
    virtual bool everywhere(bool mine) = 0;
    // received[k] = what part k put in its sent[rank()]: one count per part.
    virtual void allToAllCounts(const uint64_t* sent, uint64_t* received) = 0;
    // Part k's records [send_first[j], + send_count[j]) go to part j, which finds them at
    // [recv_first[k], + recv_count[k]) of recv; the counts agree with allToAllCounts.
    virtual void allToAllEvents(const PixelEvent* send, const int* send_count, const int* send_first,
                                PixelEvent* recv, const int* recv_count, const int* recv_first) = 0;
    // words[0..count) united (bitwise or) over every part, on every part; count shared.
    virtual void unite(uint64_t* words, size_t count) = 0;
    // The least of every part's value, on every part.
    virtual double minimum(double mine) = 0;
    // The sum of every part's value at root (0 elsewhere).
    virtual uint64_t sumAt(uint64_t mine, int root) = 0;
    // Moves bytes to the root: every part calls it with its own transfers (the root with one per
    // sender and tag, a sender with its own), perhaps none; returns once all of its are done.
    virtual void transfer(const std::vector<PixelTransfer>& transfers) = 0;
};

}  // namespace isoplane
