// SPDX-License-Identifier: BSD-3-Clause
// PNG reader: any PNG colour type and bit depth (grey, grey+alpha, palette, RGB, RGBA; 1 to 16
// bits) -> premultiplied float RGBA. The file is read into memory first so that a truncated file is
// reported as such rather than as a libpng I/O error.
#include <cstdio>
#include <cstring>
#include <png.h>

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/image/png_errors.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

constexpr uint32_t kMaxSide = 65536;
constexpr uint64_t kMaxPixels = uint64_t(1) << 26;  // 1 GiB as float RGBA

struct ReadContext {
    const uint8_t* data;
    size_t size;
    size_t pos;
    char message[256];
};

struct Decoded {
    uint32_t width = 0, height = 0;
    int bits = 0;
    std::vector<uint8_t> pixels;
    std::vector<png_bytep> rows;
};


void onRead(png_structp png, png_bytep out, png_size_t n) {
    auto* ctx = static_cast<ReadContext*>(png_get_io_ptr(png));
    if (n > ctx->size - ctx->pos) png_error(png, "the file is truncated");
    std::memcpy(out, ctx->data + ctx->pos, n);
    ctx->pos += n;
}

// libpng reports errors by longjmp: no object with a destructor lives in this frame; every buffer
// belongs to *out, which the caller owns.
bool decode(ReadContext* ctx, Decoded* out) {
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, ctx, png_detail::onError<ReadContext>,
                                             png_detail::onWarning);
    if (!png) {
        std::snprintf(ctx->message, sizeof ctx->message, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info) std::snprintf(ctx->message, sizeof ctx->message, "out of memory");
        png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        return false;
    }
    png_set_read_fn(png, ctx, onRead);
    png_set_user_limits(png, kMaxSide, kMaxSide);
    png_read_info(png, info);
    png_uint_32 w = 0, h = 0;
    int depth = 0, color = 0, interlace = 0;
    png_get_IHDR(png, info, &w, &h, &depth, &color, &interlace, nullptr, nullptr);
    if (uint64_t(w) * uint64_t(h) > kMaxPixels) png_error(png, "the image has too many pixels");
    // Normalise every colour type to 8- or 16-bit RGBA.
    png_set_expand(png);
    png_set_gray_to_rgb(png);
    if (!(color & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS)) {
        png_set_add_alpha(png, depth == 16 ? 0xffff : 0xff, PNG_FILLER_AFTER);
    }
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    out->width = w;
    out->height = h;
    out->bits = png_get_bit_depth(png, info);
    size_t row_bytes = png_get_rowbytes(png, info);
    if (png_get_channels(png, info) != 4 || (out->bits != 8 && out->bits != 16) ||
        row_bytes != size_t(w) * 4 * size_t(out->bits / 8)) {
        png_error(png, "unexpected layout after conversion to RGBA");
    }
    // What the file can hold: deflate expands its IDAT bytes at most 1032:1, and the conversion to
    // RGBA at most 32:1 (1-bit grey to 8-bit RGBA); a larger declared image is refused before its
    // buffer is allocated.
    if (uint64_t(row_bytes) * h > uint64_t(ctx->size) * 1032 * 32)
        png_error(png, "the image's size is more than the file's bytes can hold");
    out->pixels.resize(row_bytes * h);
    out->rows.resize(h);
    for (png_uint_32 y = 0; y < h; ++y) out->rows[y] = &out->pixels[size_t(y) * row_bytes];
    png_read_image(png, out->rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

}  // namespace

Image readPng(const std::string& path) {
    std::vector<uint8_t> bytes = readWholeFile(path, "PNG");
    if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
        throw Error("Cannot read '" + path + "': it is not a PNG file (no PNG signature).");
    }
    ReadContext ctx{bytes.data(), bytes.size(), 0, {0}};
    Decoded d;
    if (!decode(&ctx, &d)) {
        throw Error("Cannot read PNG '" + path + "': " + ctx.message + ".");
    }
    Image image{int(d.width), int(d.height)};
    const double maxv = d.bits == 8 ? 255.0 : 65535.0;
    const size_t n = size_t(d.width) * size_t(d.height);
    for (size_t i = 0; i < n; ++i) {
        double s[4];
        for (int c = 0; c < 4; ++c) {
            size_t k = i * 4 + size_t(c);
            unsigned q = d.bits == 8 ? d.pixels[k] : (unsigned(d.pixels[2 * k]) << 8) | d.pixels[2 * k + 1];
            s[c] = q / maxv;
        }
        for (int c = 0; c < 3; ++c) image.rgba[i * 4 + size_t(c)] = float(s[c] * s[3]);
        image.rgba[i * 4 + 3] = float(s[3]);
    }
    return image;
}

}  // namespace isoplane
