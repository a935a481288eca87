// SPDX-License-Identifier: BSD-3-Clause
// libpng's error and warning callbacks, shared by the PNG reader and writer (internal to
// formats/image). The context passed to png_create_*_struct is a Context with a
// `char message[256]`: an error keeps libpng's message there and returns by longjmp to the
// caller's setjmp; warnings are dropped (a file that decodes is accepted).
#pragma once

#include <png.h>

#include <cstdio>

namespace isoplane {
namespace png_detail {

template <class Context>
void onError(png_structp png, png_const_charp msg) {
    auto* ctx = static_cast<Context*>(png_get_error_ptr(png));
    std::snprintf(ctx->message, sizeof ctx->message, "%s", msg);
    png_longjmp(png, 1);
}

inline void onWarning(png_structp, png_const_charp) {}

}  // namespace png_detail
}  // namespace isoplane
