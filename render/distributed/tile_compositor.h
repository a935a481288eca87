// SPDX-License-Identifier: BSD-3-Clause
// Sort-last compositing of the partial images of a distributed render (docs/design/distributed.md,
// docs/design/compositing.md), from the pixel changes each process recorded
// (render/partial_image.h), over any transport with the collectives of exchange.h: MPI processes
// (mpi_exchange.h) or parts simulated in one process (thread_exchange.h). The operator's row
// (render/ops/operator.h) says how changes replay, whether pixels keep masks and what resolve
// runs after the replay.
//
// Tiles owned by their front-most process. The image is cut into kCompositeTile x kCompositeTile
// tiles. Every process tells every other which tiles it changed (one bit a tile); a tile belongs
// to the first process in visibility order that changed it. No process in front of the owner
// touched the tile, so the whole render's pixels there are the owner's own changes replayed onto
// empty pixels, followed by the changes of the processes behind it in their order: those are the
// only changes that travel, each once, to the tile's owner. Each owner then resolves its tiles
// (the coverage crack resolve needs only whether each neighbouring pixel is half covered: one bit
// a pixel, united over the processes) and converts them to the bytes the files need, which the
// root gathers. With a surface of depth complexity 1 (a sphere) almost nothing but the finished
// tiles moves; hidden layers add their changes in the tiles they share with a surface in front.
//
// Why not binary swap. It halves the image between pairs of processes in log2(N) rounds and needs
// an operator that combines two partial images into one of the same kind. Neither renderer
// operator does that exactly (partial_image.h); what combines exactly is a replay, in visibility
// order, of the changes, which binary swap would forward again in every round (about log2(N) / 2
// times the bytes) for no gain in exactness. Why not direct send by row bands (the first design):
// every change then travels to a band owner, the front-most process's included, which for a
// surface seen once moves every change (12 bytes each, about 20 bytes a pixel) where the tiles
// move a bit a tile.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/image/image.h"
#include "render/distributed/exchange.h"
#include "render/ops/operator.h"
#include "render/partial_image.h"
#include "runtime/isoplane.h"

namespace isoplane {

constexpr int kCompositeTile = 8;  // pixels along each side of a tile

// Zero-filled memory from allocateLarge (common/huge_pages.h): compositing's buffers are fresh
// memory written at once, and on the virtual machines this is measured on the first touch of a
// 4 KiB page costs about 13 us (3 ms a MiB, more than copying it), so large ones are faulted in
// once per 2 MiB where the kernel has transparent huge pages. Throws std::bad_alloc when the
// memory is not there.
class FreshBytes {
public:
    FreshBytes() = default;
    explicit FreshBytes(size_t size);
    ~FreshBytes();
    FreshBytes(FreshBytes&& other) noexcept : data_(other.data_), size_(other.size_) { other.data_ = nullptr, other.size_ = 0; }
    FreshBytes& operator=(FreshBytes&& other) noexcept;
    FreshBytes(const FreshBytes&) = delete;
    FreshBytes& operator=(const FreshBytes&) = delete;
    uint8_t* data() const { return data_; }
    size_t size() const { return size_; }
    template <class T>
    T* as() const { return reinterpret_cast<T*>(data_); }

private:
    uint8_t* data_ = nullptr;
    size_t size_ = 0;
};

// What the root receives: the premultiplied float image and/or the PNG samples writePng would
// store for it (formats/image/image_io.h: pngSamples), each converted where its tile was
// composited.
struct CompositeOutput {
    bool float_rgba = false;
    int png_bits = 0;                // 8 or 16; 0: no PNG samples
    bool have_background = false;    // PNG samples composited over background (opaque)
    float background[3] = {0, 0, 0};
};

// A failure every process of the compositing meets alike (so every one throws it and none is
// left waiting in a collective).
struct CompositeError : Error {
    explicit CompositeError(const std::string& message) : Error(message) {}
};

struct CompositeResult {
    Image image;                    // the root's, float_rgba: the whole image (empty elsewhere)
    const uint8_t* png = nullptr;   // the root's, png_bits: the whole image's PNG samples, row 0 first,
    Image held;                     //   in the memory of the root's render's image
    FreshBytes png_held;            //   or in fresh memory (with float_rgba, or where it has no image)
    uint64_t pixels_closed = 0;     // the root's: pixels the coverage resolve made opaque, every tile
    uint64_t tiles_owned = 0, events_replayed = 0, events_sent = 0;  // this process's
    uint64_t bytes_sent = 0, bytes_received = 0;  // this process's, to and from the others
    double classify_s = 0, replay_s = 0, exchange_s = 0, resolve_s = 0, convert_s = 0, gather_s = 0;
    double total_s() const { return classify_s + replay_s + exchange_s + resolve_s + convert_s + gather_s; }
};

// Collective over ex: every process calls it with the same operator, order, size and output.
// events: this process's recorded changes, one list per render band, each list in the order made
// (a pixel's changes lie in one list). own: the image its render drew from those changes
// (Renderer::render's, the coverage resolve included), width x height, or empty when it recorded
// nothing: used in place as the start of the tiles this process owns, and its memory then holds
// the pixels the process sends; at the root it becomes the result's image or holds its PNG
// samples. Either way its contents are used up.
// order: the ranks of ex front to back along the view direction. Throws CompositeError when the
// changes or pixels exceed what one MPI message can count, and when a composited pixel is not
// finite (PNG samples); Error when own does not fit. The transport's own failures are its own
// (MPI's abort the job: MPI_ERRORS_ARE_FATAL).
// The replay order is the contract that makes the result exact: a tile's owner is the first of
// `order` to change it, and the changes it receives are replayed source by source in `order`,
// whatever order they arrive in.
CompositeResult compositeTiles(PartExchange& ex, const CompositeOperator& op,
                               const std::vector<std::vector<PixelEvent>>& events, Image& own,
                               const std::vector<int>& order, int width, int height, const CompositeOutput& output,
                               int root = 0);

}  // namespace isoplane
