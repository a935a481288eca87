// PNG writer: premultiplied float RGBA -> straight-alpha RGBA, 8 or 16 bits, through libpng, encoded
// into memory and then written atomically. No gamma chunk: the values are written as computed.
#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstring>
#include <png.h>

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/image/png_errors.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

struct WriteContext {
    std::vector<uint8_t>* out;
    char message[256];
};


void onWrite(png_structp png, png_bytep data, png_size_t n) {
    auto* ctx = static_cast<WriteContext*>(png_get_io_ptr(png));
    ctx->out->insert(ctx->out->end(), data, data + n);
}
void onFlush(png_structp) {}

// libpng reports errors by longjmp, so this function holds no object with a destructor between
// setjmp and the end; rows points into a buffer the caller owns.
bool encode(WriteContext* ctx, int width, int height, int bits, png_bytep* rows) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, png_detail::onError<WriteContext>,
                                              png_detail::onWarning);
    if (!png) {
        std::snprintf(ctx->message, sizeof ctx->message, "out of memory");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        if (!info) std::snprintf(ctx->message, sizeof ctx->message, "out of memory");
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_set_write_fn(png, ctx, onWrite, onFlush);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bits, PNG_COLOR_TYPE_RGB_ALPHA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

void writePng(const std::string& path, const Image& image, int bits, const float* background_rgb) {
    if (bits != 8 && bits != 16) {
        throw Error("Cannot write PNG '" + path + "': bit depth " + std::to_string(bits) +
                    " is not 8 or 16.");
    }
    if (image.width <= 0 || image.height <= 0 || image.width > 1000000 || image.height > 1000000 ||
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) {
        throw Error("Cannot write PNG '" + path + "': the image is " + std::to_string(image.width) +
                    "x" + std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                    " samples, not a non-empty width*height*4.");
    }
    const double maxv = bits == 8 ? 255.0 : 65535.0;
    const size_t row_bytes = size_t(image.width) * 4 * size_t(bits / 8);
    std::vector<uint8_t> pixels(row_bytes * size_t(image.height));
    for (int y = 0; y < image.height; ++y) {
        uint8_t* row = &pixels[size_t(y) * row_bytes];
        for (int x = 0; x < image.width; ++x) {
            const float* p = image.pixel(x, y);
            for (int c = 0; c < 4; ++c) {
                if (!std::isfinite(p[c])) {
                    throw Error("Cannot write PNG '" + path + "': pixel (" + std::to_string(x) + ", " +
                                std::to_string(y) + ") holds a non-finite value.");
                }
            }
            double a = std::clamp(double(p[3]), 0.0, 1.0);
            double out[4];
            for (int c = 0; c < 3; ++c) {
                if (background_rgb) {
                    out[c] = double(p[c]) + (1.0 - a) * double(background_rgb[c]);
                } else {
                    out[c] = a > 0 ? double(p[c]) / a : 0.0;  // PNG stores straight alpha
                }
                out[c] = std::clamp(out[c], 0.0, 1.0);
            }
            out[3] = background_rgb ? 1.0 : a;
            for (int c = 0; c < 4; ++c) {
                unsigned q = unsigned(std::lround(out[c] * maxv));
                if (bits == 8) {
                    row[size_t(x) * 4 + size_t(c)] = uint8_t(q);
                } else {  // PNG samples are big-endian
                    row[(size_t(x) * 4 + size_t(c)) * 2] = uint8_t(q >> 8);
                    row[(size_t(x) * 4 + size_t(c)) * 2 + 1] = uint8_t(q & 0xff);
                }
            }
        }
    }
    std::vector<png_bytep> rows(size_t(image.height));
    for (int y = 0; y < image.height; ++y) rows[size_t(y)] = &pixels[size_t(y) * row_bytes];
    std::vector<uint8_t> encoded;
    WriteContext ctx{&encoded, {0}};
    if (!encode(&ctx, image.width, image.height, bits, rows.data())) {
        throw Error("Cannot encode PNG '" + path + "': libpng says: " + ctx.message + ".");
    }
    writeFileAtomically(path, encoded, "PNG");
}

}  // namespace isoplane
