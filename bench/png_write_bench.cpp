// SPDX-License-Identifier: BSD-3-Clause
// PNG image-data encoding of rendered frames: isoplane's run-matching deflate
// (formats/image/png_deflate.h) against libpng with zlib at level 1 and the Sub filter (the encoder
// isoplane used before), alternated per repeat, on the samples writePng would store for each PNG
// given (read back to float first); and the conversion of the float pixels into those samples,
// pngSamples (the AVX2 kernel where the CPU has it) against pngSamplesBaseline, alternated too.
// One JSON line per file: median ms of each and sizes in bytes.
//
//     png_write_bench FRAME.png [FRAME.png ...] [--repeats 15]
#include <cstdio>
#include <cstring>
#include <png.h>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "common/json.h"
#include "formats/image/image_io.h"
#include "formats/image/png_deflate.h"

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t n) {
    auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + n);
}

std::vector<uint8_t> libpngLevel1(int width, int height, const uint8_t* samples) {
    std::vector<uint8_t> out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        std::fprintf(stderr, "png_write_bench: libpng failed\n");
        std::exit(1);
    }
    png_set_write_fn(png, &out, appendBytes, nullptr);
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) png_write_row(png, samples + size_t(y) * size_t(width) * 4);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    int repeats = 15;
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::atoi(argv[++i]);
        else files.push_back(argv[i]);
    }
    if (files.empty() || repeats < 1) {
        std::fprintf(stderr, "usage: png_write_bench FRAME.png [FRAME.png ...] [--repeats N]\n");
        return 2;
    }
    for (const std::string& file : files) {
        const isoplane::Image image = isoplane::readPng(file);
        const size_t count = size_t(image.width) * size_t(image.height);
        std::vector<uint8_t> samples(count * 4);
        isoplane::pngSamples(image.rgba.data(), count, 8, nullptr, samples.data());
        std::vector<double> ours, theirs, convert, convert_baseline;
        size_t our_bytes = 0, their_bytes = 0;
        std::vector<uint8_t> converted(samples.size());
        for (int r = 0; r < repeats; ++r) {
            double t0 = isoplane_bench::now();
            isoplane::pngSamples(image.rgba.data(), count, 8, nullptr, converted.data());
            convert.push_back(isoplane_bench::now() - t0);
            t0 = isoplane_bench::now();
            isoplane::pngSamplesBaseline(image.rgba.data(), count, 8, nullptr, converted.data());
            convert_baseline.push_back(isoplane_bench::now() - t0);
            t0 = isoplane_bench::now();
            our_bytes = isoplane::deflatePngRows(samples.data(), size_t(image.width) * 4, size_t(image.height), 4).size();
            ours.push_back(isoplane_bench::now() - t0);
            t0 = isoplane_bench::now();
            their_bytes = libpngLevel1(image.width, image.height, samples.data()).size();
            theirs.push_back(isoplane_bench::now() - t0);
        }
        isoplane::json::Object line;
        line.add("bench", "png_write").add("file", file).add("width", image.width).add("height", image.height);
        line.add("repeats", repeats).add("run_deflate_ms", 1e3 * isoplane_bench::median(ours), "%.3f");
        line.add("libpng_zlib1_ms", 1e3 * isoplane_bench::median(theirs), "%.3f");
        line.add("speedup", isoplane_bench::median(theirs) / isoplane_bench::median(ours), "%.2f");
        line.add("run_deflate_idat_bytes", our_bytes).add("libpng_zlib1_file_bytes", their_bytes);
        line.add("samples_ms", 1e3 * isoplane_bench::median(convert), "%.3f");
        line.add("samples_baseline_ms", 1e3 * isoplane_bench::median(convert_baseline), "%.3f");
        line.add("samples_speedup", isoplane_bench::median(convert_baseline) / isoplane_bench::median(convert), "%.2f");
        std::puts(line.text().c_str());
    }
    return 0;
}
