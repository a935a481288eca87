// SPDX-License-Identifier: BSD-3-Clause
// What isoview's page may ask for, as isorender command lines: the page's query parameters become
// isorender options, parsed by isorender's own option declarations (tools/render_args.h), so that
// the image served for a request is the image `isorender INPUT ARGS -o OUT.png` writes, and the
// command the page copies is that command line.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "tools/render_args.h"

namespace isoplane {
namespace viewer {

// A request the server refuses: answered with status 400 and this message.
struct BadRequest : Error {
    explicit BadRequest(const std::string& message) : Error(message) {}
};

using Query = std::vector<std::pair<std::string, std::string>>;

// One image as isorender renders it.
struct RenderCommand {
    std::vector<std::string> args;  // isorender's arguments after INPUT, without -o
    cli::TableChoice table;
    RenderOptions opt;              // iso, view, lighting and threads set as isorender sets them
    int bits = 8;                   // --png16: 16
    bool have_background = false;
    float background[3] = {0, 0, 0};
    VolumeLoadOptions load;         // --raw-*
};

// Parses `isorender INPUT ARGS` with isorender's options (-o not required). BadRequest with the
// parser's message for anything isorender refuses, and for a sequence (a list or sweep of
// isovalues, --turntable, --views) or an output file: one request is one image, sent back.
RenderCommand parseRenderCommand(const std::string& input, const std::vector<std::string>& args);

// A query parameter of the page and the isorender option it stands for. A flag's value is "1"
// (given) or "0" (not given). max_count: how often it may be given (1: once; --light, --surface
// and --clip repeat up to the most the renderer draws).
struct PageKey {
    const char* key;
    const char* option;
    bool flag;
    size_t max_count;
};
// In the order their options go on a command line.
const std::vector<PageKey>& pageKeys();

constexpr size_t kMaxValueLength = 120;
constexpr size_t kMaxLights = 8;
constexpr size_t kMaxSurfaces = 16;  // the renderer's most layers (render/traversal.h kMaxSurfaceLayers)

// The isorender arguments of the page's parameters, in pageKeys() order. Parameters that are not
// page keys are skipped when listed in `ignored` (the token, the sequence number...). BadRequest
// for any other key, a key given more often than its max_count, a value that is empty, longer than
// kMaxValueLength, holds a character outside [0-9A-Za-z.,:+_-] or starts with "--".
std::vector<std::string> pageArguments(const Query& query, const std::vector<std::string>& ignored);

// The query parameters of a request target ("/frame?a=1&b=2"), percent-decoded ('+' is a space),
// in order, every pair kept: two equal `surface` or `light` values are two layers or lights (a
// parser that keeps one of each key=value pair would draw another image than the command's).
// BadRequest when there are more than max_params, or for a malformed percent escape.
Query parseQuery(const std::string& target, size_t max_params);

// isoview's command line: isoview INPUT [isorender options] [--port N] [--no-browser].
struct Startup {
    std::string input;
    std::vector<std::string> fixed;  // the isorender options the page does not set, for every image
    Query initial;                   // the page keys the command gave, in its order
    int port = 8765;                 // where to listen; busy: the next free port of the next 20
    bool port_given = false;         // --port: that port or failure (0: any free port)
    bool open_browser = true;        // --no-browser: print the URL only
    bool quiet = false;
};
// isoview's own options, --port and --no-browser; the others are isorender's.
const std::vector<cli::OptionDecl<Startup>>& viewerOptionDecls();

// false when --help or --version was answered. cli::UsageError for a bad command line, isorender's
// checks included.
bool parseStartup(int argc, char** argv, Startup* out);

// The command line of a POSIX shell: `isorender INPUT ARGS -o OUTPUT`, each word single-quoted when
// it holds anything but [0-9A-Za-z./,:=+_@%^-], control characters written as $'\ooo'.
std::string shellCommand(const std::string& input, const std::vector<std::string>& args, const std::string& output);

}  // namespace viewer
}  // namespace isoplane
