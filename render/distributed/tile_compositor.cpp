// SPDX-License-Identifier: BSD-3-Clause
// Compositing of recorded pixel changes in tiles owned by their front-most part (tile_compositor.h).
#include "render/distributed/tile_compositor.h"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <memory>

#include "common/huge_pages.h"
#include "formats/image/image_io.h"
#include "render/ops/operator.h"

namespace isoplane {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool bitAt(const uint64_t* bits, size_t i) { return (bits[i >> 6] >> (i & 63)) & 1; }
void setBit(uint64_t* bits, size_t i) { bits[i >> 6] |= uint64_t(1) << (i & 63); }

// Whether every process's count fits one message's count (an int, as MPI counts); every process
// learns it, so that all throw or none does and no process is left waiting in the next collective.
void agreeCountsFit(PartExchange& ex, uint64_t largest, const char* what) {
    if (!ex.everywhere(largest <= uint64_t(INT_MAX))) throw CompositeError(std::string("compositing: ") + what + " exceed one MPI message on some process; use more processes");
}

// The image's tiles, row by row.
struct TileGrid {
    int width, height, across, down;
    TileGrid(int w, int h)
        : width(w), height(h), across((w + kCompositeTile - 1) / kCompositeTile), down((h + kCompositeTile - 1) / kCompositeTile) {}
    size_t tiles() const { return size_t(across) * size_t(down); }
    size_t pixels() const { return size_t(width) * size_t(height); }
    uint32_t tileOf(uint32_t pixel) const {
        const uint32_t y = pixel / uint32_t(width), x = pixel - y * uint32_t(width);
        return (y / kCompositeTile) * uint32_t(across) + x / kCompositeTile;
    }
    // The tile's pixels: columns [x0, x1), rows [y0, y1).
    void bounds(size_t t, int& x0, int& x1, int& y0, int& y1) const {
        x0 = int(t % size_t(across)) * kCompositeTile, y0 = int(t / size_t(across)) * kCompositeTile;
        x1 = std::min(x0 + kCompositeTile, width), y1 = std::min(y0 + kCompositeTile, height);
    }
};

// A count that is the same on every process: all throw alike when it is too large.
int sameCount(uint64_t n, const char* what) {
    if (n > uint64_t(INT_MAX)) throw CompositeError(std::string("compositing: ") + what + " exceed one MPI message; use more processes");
    return int(n);
}

// Every tile's owner: the first rank in `order` whose changes touch it, -1 for tiles nobody
// touched. Each process sends every other one bit a tile. Also counts this process's changes in
// each tile (changes) and, with masks (coverage), unites into each pixel the sub-samples its
// changes covered: its own mask.
std::vector<int> tileOwners(PartExchange& ex, const CompositeOperator& op, const TileGrid& grid, const std::vector<std::vector<PixelEvent>>& events,
                            const std::vector<int>& order, uint16_t* masks, std::vector<uint32_t>& changes,
                            CompositeResult& out) {
    const size_t words = (grid.tiles() + 63) / 64, n = order.size();
    std::vector<uint64_t> mine(words, 0), all(words * n);
    changes.assign(grid.tiles(), 0);
    for (const std::vector<PixelEvent>& list : events)
        for (const PixelEvent& e : list) {
            ++changes[grid.tileOf(e.pixel)];
            if (masks) op.note_own(e, masks + e.pixel);
        }
    for (size_t t = 0; t < grid.tiles(); ++t)
        if (changes[t]) setBit(mine.data(), t);
    sameCount(words * n, "the tile maps");
    ex.allGather(mine.data(), words, all.data());
    out.bytes_sent += words * 8 * (n - 1), out.bytes_received += words * 8 * (n - 1);
    std::vector<int> owner(grid.tiles(), -1);
    for (size_t w = 0; w < words; ++w) {
        uint64_t open = ~uint64_t(0);
        for (size_t k = 0; k < n && open; ++k) {
            for (uint64_t bits = all[size_t(order[k]) * words + w] & open; bits; bits &= bits - 1)
                owner[w * 64 + size_t(__builtin_ctzll(bits))] = order[k];
            open &= ~all[size_t(order[k]) * words + w];
        }
    }
    return owner;
}

// The pixels of this process's tiles that its own coverage resolve closed, put back to empty, so
// that replaying their changes gives what the render had before the resolve. The render's image is
// the replay of its changes followed by the resolve, and the resolve makes a pixel opaque only
// where its mask is not full, while every other pixel's alpha is its coverage (popcount / 16 < 1
// unless full): so the closed pixels are those with alpha 1 and a mask not full. Returns them
// (one bit a pixel).
std::vector<uint64_t> reopenClosedPixels(const CompositeOperator& op, const TileGrid& grid, const std::vector<int>& owner,
                                         int rank, float* rgba, uint16_t* masks) {
    std::vector<uint64_t> reopened((grid.pixels() + 63) / 64, 0);
    for (size_t t = 0; t < grid.tiles(); ++t) {
        if (owner[t] != rank) continue;
        int x0, x1, y0, y1;
        grid.bounds(t, x0, x1, y0, y1);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t p = size_t(y) * size_t(grid.width) + size_t(x);
                if (!op.reopens(rgba + 4 * p, masks[p])) continue;
                setBit(reopened.data(), p);
                masks[p] = 0;
                std::fill(rgba + 4 * p, rgba + 4 * p + 4, 0.0f);
            }
    }
    return reopened;
}

// The changes this process sends, grouped by the tile's owner, each group in the order made.
struct Outgoing {
    std::vector<uint64_t> count, first;  // per rank
    std::unique_ptr<PixelEvent[]> records;
};

// This process's changes: those of the pixels reopened above replayed (each pixel's in their
// order), those of other processes' tiles sorted by the tile's owner, in order, into a buffer of
// exactly their number. The render's image already holds the rest.
Outgoing sortOwnChanges(const CompositeOperator& op, const TileGrid& grid, const std::vector<int>& owner, int rank,
                        const std::vector<uint32_t>& changes, const std::vector<uint64_t>& reopened,
                        const std::vector<std::vector<PixelEvent>>& events, float* rgba, uint16_t* masks, size_t n,
                        CompositeResult& out) {
    Outgoing o;
    o.count.assign(n, 0), o.first.assign(n, 0);
    for (size_t t = 0; t < grid.tiles(); ++t)
        if (changes[t] && owner[t] != rank) o.count[size_t(owner[t])] += changes[t];
    uint64_t total = 0;
    for (size_t k = 0; k < n; ++k) o.first[k] = total, total += o.count[k];
    o.records.reset(new PixelEvent[total]);
    std::vector<uint64_t> at = o.first;
    if (total == 0 && reopened.empty()) return o;
    for (const std::vector<PixelEvent>& list : events)
        for (const PixelEvent& e : list) {
            const int k = owner[grid.tileOf(e.pixel)];
            if (k != rank) {
                o.records[at[size_t(k)]++] = e;
            } else if (!reopened.empty() && bitAt(reopened.data(), e.pixel)) {
                op.replay(&e, 1, 0, grid.pixels(), rgba, masks);
                ++out.events_replayed;
            }
        }
    return o;
}

// One exchange: every process sends each tile owner its changes there; the owner replays them
// source by source in visibility order (every source lies behind the owner).
void exchangeAndReplay(PartExchange& ex, const CompositeOperator& op, const TileGrid& grid, const std::vector<int>& order,
                       const Outgoing& outgoing, float* rgba, uint16_t* masks, CompositeResult& out) {
    auto t0 = Clock::now();
    const size_t n = order.size();
    std::vector<uint64_t> incoming(n);
    ex.allToAllCounts(outgoing.count.data(), incoming.data());
    uint64_t sent = 0, received = 0;
    for (size_t k = 0; k < n; ++k) sent += outgoing.count[k], received += incoming[k];
    agreeCountsFit(ex, std::max(sent, received), "the changes exchanged");
    std::vector<int> send_count(n), send_displ(n), recv_count(n), recv_displ(n);
    for (size_t k = 0, at = 0; k < n; ++k) {
        send_count[k] = int(outgoing.count[k]), send_displ[k] = int(outgoing.first[k]);
        recv_count[k] = int(incoming[k]), recv_displ[k] = int(at), at += incoming[k];
    }
    std::unique_ptr<PixelEvent[]> recv(new PixelEvent[received]);
    ex.allToAllEvents(outgoing.records.get(), send_count.data(), send_displ.data(), recv.get(), recv_count.data(),
                      recv_displ.data());
    out.events_sent = sent;
    out.bytes_sent += sent * sizeof(PixelEvent), out.bytes_received += received * sizeof(PixelEvent);
    out.exchange_s = secondsSince(t0);

    t0 = Clock::now();
    for (int src : order)
        op.replay(recv.get() + recv_displ[size_t(src)], size_t(recv_count[size_t(src)]), 0, grid.pixels(), rgba, masks);
    out.events_replayed += received;
    out.replay_s += secondsSince(t0);
}

// The coverage resolve of this process's tiles (closeCoverageCracks, render/coverage.h). It needs
// of every neighbouring pixel only whether it is half covered: that bit, united over the
// processes' tiles, stands in for the masks of the tiles around this process's own, as full or
// empty masks, which the resolve leaves alone. Returns the pixels this process closed.
uint64_t resolveOwnTiles(PartExchange& ex, const CompositeOperator& op, const TileGrid& grid, const std::vector<int>& owner, int rank, float* rgba,
                         uint16_t* masks, CompositeResult& out) {
    const size_t W = size_t(grid.width), words = (grid.pixels() + 63) / 64;
    std::vector<uint64_t> half(words, 0);
    int row_lo = grid.height, row_hi = 0;
    for (size_t t = 0; t < grid.tiles(); ++t) {
        if (owner[t] != rank) continue;
        int x0, x1, y0, y1;
        grid.bounds(t, x0, x1, y0, y1);
        row_lo = std::min(row_lo, y0), row_hi = std::max(row_hi, y1);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t p = size_t(y) * W + size_t(x);
                if (op.summary(masks[p])) setBit(half.data(), p);
            }
    }
    sameCount(words, "the half-coverage map");
    ex.unite(half.data(), words);
    if (ex.size() > 1) out.bytes_sent += words * 8, out.bytes_received += words * 8;  // its share, the union
    if (row_lo >= row_hi) return 0;
    // Other tiles hold this process's own masks, or none: the bit stands in for them, so that the
    // resolve reads the right neighbours and changes no pixel outside this process's tiles.
    for (size_t t = 0; t < grid.tiles(); ++t) {
        if (owner[t] == rank) continue;
        int x0, x1, y0, y1;
        grid.bounds(t, x0, x1, y0, y1);
        if (y1 < row_lo - 1 || y0 > row_hi) continue;
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t p = size_t(y) * W + size_t(x);
                masks[p] = op.expand(bitAt(half.data(), p));
            }
    }
    return op.resolve(masks, grid.width, grid.height, row_lo, row_hi, rgba);
}

// Pixels [first, first + count) of one row, all of one owner.
using Run = PixelPiece;

// Every process's pixels as runs in row-major order, neighbouring tiles of one owner merged; the
// last list holds the pixels nobody touched.
std::vector<std::vector<Run>> pixelRuns(const TileGrid& grid, const std::vector<int>& owner, size_t processes) {
    std::vector<std::vector<Run>> runs(processes + 1);
    for (int y = 0; y < grid.height; ++y) {
        const size_t tiles = size_t(y / kCompositeTile) * size_t(grid.across), row = size_t(y) * size_t(grid.width);
        int previous = -2;
        for (int tx = 0; tx < grid.across; ++tx) {
            const int o = owner[tiles + size_t(tx)];
            const size_t x0 = size_t(tx) * kCompositeTile, x1 = std::min(x0 + kCompositeTile, size_t(grid.width));
            std::vector<Run>& list = runs[o < 0 ? processes : size_t(o)];
            if (o == previous) list.back().count += x1 - x0;
            else list.push_back({row + x0, x1 - x0});
            previous = o;
        }
    }
    return runs;
}

size_t pixelCount(const std::vector<Run>& runs) {
    size_t n = 0;
    for (const Run& r : runs) n += r.count;
    return n;
}

// The conversion of pixels to the files' bytes. It works in the memory of the process's own image,
// which its render has faulted in already (fresh memory costs more than the conversion here): a
// pixel's 16 bytes are read before its at most 16 bytes are written, at or before them, so pixels
// taken in increasing order can be written over their own image, packed or in their final places.
struct Conversion {
    const CompositeOutput& output;
    size_t png_bytes;     // PNG bytes a pixel: 4, 8, or 0 without PNG
    double bad = HUGE_VAL;  // the first pixel that is not finite

    explicit Conversion(const CompositeOutput& o) : output(o), png_bytes(o.png_bits ? size_t(o.png_bits / 8) * 4 : 0) {}
    void samples(const float* rgba, const Run& run, size_t at, uint8_t* png) {
        const size_t done = pngSamples(rgba + 4 * at, run.count, output.png_bits,
                                       output.have_background ? output.background : nullptr, png);
        if (done < run.count) bad = std::min(bad, double(run.first + done));
    }
    // This process's runs packed in order into its own image's memory: the floats or, without
    // them, the PNG samples; with both, the samples go to fresh memory, png_fresh.
    void pack(const std::vector<Run>& runs, float* rgba, uint8_t*& floats, uint8_t*& png, FreshBytes& png_fresh) {
        uint8_t* const base = reinterpret_cast<uint8_t*>(rgba);
        floats = output.float_rgba ? base : nullptr;
        if (png_bytes) png = output.float_rgba ? (png_fresh = FreshBytes(pixelCount(runs) * png_bytes)).data() : base;
        size_t at = 0;
        for (const Run& r : runs) {
            // The samples read the floats before they move down over them.
            if (png_bytes) samples(rgba, r, r.first, png + at * png_bytes);
            if (floats) std::memmove(floats + 16 * at, rgba + 4 * r.first, 16 * r.count);
            at += r.count;
        }
    }
    // The root's runs converted into their final places and the pixels nobody touched made blank,
    // in increasing order; the other processes' pixels arrive in their places afterwards.
    void place(const std::vector<Run>& mine, const std::vector<Run>& nobody, float* rgba, uint8_t* png) {
        const float empty[4] = {0, 0, 0, 0};
        uint8_t blank[8] = {0};
        if (png_bytes) pngSamples(empty, 1, output.png_bits, output.have_background ? output.background : nullptr, blank);
        size_t a = 0, b = 0;
        while (a < mine.size() || b < nobody.size()) {
            const bool own = b == nobody.size() || (a < mine.size() && mine[a].first < nobody[b].first);
            const Run r = own ? mine[a++] : nobody[b++];
            if (own) {
                if (png_bytes) samples(rgba, r, r.first, png + r.first * png_bytes);
                continue;
            }
            if (png_bytes)
                for (size_t p = r.first; p < r.first + r.count; ++p) std::memcpy(png + p * png_bytes, blank, png_bytes);
            if (output.float_rgba) std::fill(rgba + 4 * r.first, rgba + 4 * (r.first + r.count), 0.0f);
        }
    }
};

// Every process converts the pixels it owns; the root places its own in the image and receives
// the others' into theirs. Throws CompositeError, on every process, when a pixel is not finite.
void gatherPixels(PartExchange& ex, const TileGrid& grid, const std::vector<int>& owner, int rank, int root, Image& own,
                  const CompositeOutput& output, CompositeResult& out) {
    const size_t n = size_t(ex.size());
    const std::vector<std::vector<Run>> runs = pixelRuns(grid, owner, n);
    const auto t0 = Clock::now();
    Conversion convert(output);
    const size_t pb = convert.png_bytes;
    uint8_t *floats = nullptr, *png = nullptr;
    if (rank != root) {
        if (!runs[size_t(rank)].empty()) convert.pack(runs[size_t(rank)], own.rgba.data(), floats, png, out.png_held);
    } else {
        // The image in the root's own memory where it has an image, else in fresh memory.
        if (output.float_rgba) {
            out.image = own.rgba.empty() ? Image(grid.width, grid.height) : std::move(own);
            floats = reinterpret_cast<uint8_t*>(out.image.rgba.data());
        } else if (!own.rgba.empty()) {
            out.held = std::move(own);
        }
        float* const rgba = output.float_rgba ? out.image.rgba.data() : out.held.rgba.data();
        if (pb) {
            const bool in_place = !output.float_rgba && !out.held.rgba.empty();
            png = in_place ? reinterpret_cast<uint8_t*>(rgba) : (out.png_held = FreshBytes(grid.pixels() * pb)).data();
        }
        convert.place(runs[size_t(root)], runs[n], rgba, png);
        out.png = png;
    }
    out.convert_s = secondsSince(t0);
    convert.bad = ex.minimum(convert.bad);
    if (convert.bad != HUGE_VAL)
        throw CompositeError("compositing: pixel (" + std::to_string(size_t(convert.bad) % size_t(grid.width)) + ", " +
                             std::to_string(size_t(convert.bad) / size_t(grid.width)) + ") is not a finite value");
    // Every process's message sizes, known to all: all refuse alike what one message cannot count.
    std::vector<size_t> pixels(n);
    for (size_t k = 0; k < n; ++k) pixels[k] = pixelCount(runs[k]), sameCount(pixels[k] * 16, "the pixels of one process");
    std::vector<PixelTransfer> transfers;
    for (size_t k = 0; k < n; ++k) {
        if (int(k) == root || pixels[k] == 0 || (rank != root && int(k) != rank)) continue;
        for (int part = 0; part < 2; ++part) {
            uint8_t* const data = part == 0 ? floats : png;
            const size_t unit = part == 0 ? (output.float_rgba ? 16 : 0) : pb;
            if (!unit) continue;
            if (rank == root) {
                transfers.push_back({int(k), part, data, pixels[k] * unit, unit, &runs[k]});
                out.bytes_received += pixels[k] * unit;
            } else {
                transfers.push_back({root, part, data, pixels[k] * unit, unit, nullptr});
                out.bytes_sent += pixels[k] * unit;
            }
        }
    }
    ex.transfer(transfers);
}

}  // namespace

FreshBytes::FreshBytes(size_t size) : size_(size) {
    if (size == 0) return;
    data_ = static_cast<uint8_t*>(allocateLarge(size));
    if (size < kHugePageMinimum) std::memset(data_, 0, size);  // larger ones are fresh mappings: zero
}

FreshBytes::~FreshBytes() { releaseLarge(data_, size_); }

FreshBytes& FreshBytes::operator=(FreshBytes&& other) noexcept {
    if (this != &other) {
        releaseLarge(data_, size_);
        data_ = other.data_, size_ = other.size_;
        other.data_ = nullptr, other.size_ = 0;
    }
    return *this;
}

CompositeResult compositeTiles(PartExchange& ex, const CompositeOperator& op, const std::vector<std::vector<PixelEvent>>& events,
                               Image& own, const std::vector<int>& order, int width, int height,
                               const CompositeOutput& output, int root) {
    const int rank = ex.rank();
    CompositeResult out;
    const TileGrid grid(width, height);
    bool have_events = false;
    for (const std::vector<PixelEvent>& list : events) have_events |= !list.empty();
    if (have_events && (own.width != width || own.height != height || own.rgba.size() != 4 * grid.pixels()))
        throw Error("compositing: the render's image is " + std::to_string(own.width) + "x" + std::to_string(own.height) +
                    ", not the composited " + std::to_string(width) + "x" + std::to_string(height));
    float* const rgba = own.rgba.empty() ? nullptr : own.rgba.data();

    auto t0 = Clock::now();
    const FreshBytes mask_bytes(op.keeps_masks ? 2 * grid.pixels() : 0);
    uint16_t* const masks = mask_bytes.as<uint16_t>();
    std::vector<uint32_t> changes;  // this process's in each tile
    const std::vector<int> owner = tileOwners(ex, op, grid, events, order, masks, changes, out);
    for (int o : owner) out.tiles_owned += o == rank;
    out.classify_s = secondsSince(t0);

    t0 = Clock::now();
    const std::vector<uint64_t> reopened =
        op.resolves && out.tiles_owned ? reopenClosedPixels(op, grid, owner, rank, rgba, masks) : std::vector<uint64_t>();
    const Outgoing outgoing =
        sortOwnChanges(op, grid, owner, rank, changes, reopened, events, rgba, masks, order.size(), out);
    out.replay_s = secondsSince(t0);
    exchangeAndReplay(ex, op, grid, order, outgoing, rgba, masks, out);

    t0 = Clock::now();
    uint64_t closed = op.resolves ? resolveOwnTiles(ex, op, grid, owner, rank, rgba, masks, out) : 0;
    closed = ex.sumAt(closed, root);
    out.pixels_closed = rank == root ? closed : 0;
    out.resolve_s = secondsSince(t0);

    t0 = Clock::now();
    gatherPixels(ex, grid, owner, rank, root, own, output, out);
    out.gather_s = secondsSince(t0) - out.convert_s;
    return out;
}

}  // namespace isoplane
