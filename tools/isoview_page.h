// SPDX-License-Identifier: BSD-3-Clause
// The files of isoview's page (tools/isoview/page), compiled into the program by
// tools/isoview/embed_page.cmake, so that the page needs nothing from the disk or the internet.
#pragma once

#include <cstddef>
#include <string>

namespace isoplane {
namespace viewer {

struct PageFile {
    const char* path;          // "/index.html"
    const char* content_type;
    const unsigned char* data;
    size_t size;
};

// The file served at `path`, or nullptr.
const PageFile* findPageFile(const std::string& path);

}  // namespace viewer
}  // namespace isoplane
