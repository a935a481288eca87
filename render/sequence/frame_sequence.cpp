// SPDX-License-Identifier: BSD-3-Clause
// Frames, views files, file name patterns and the frame writer (frame_sequence.h).
#include "render/sequence/frame_sequence.h"

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "runtime/regular_file.h"

namespace isoplane {

namespace {

std::string trim(const std::string& s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

// The comma-separated numbers of a views file's line, as the command line's number lists read
// them: each part all of one strtod number, finite; false for anything else or for a count
// outside lo..hi.
bool finiteNumbers(const std::string& line, size_t lo, size_t hi, std::vector<double>* out) {
    out->clear();
    for (size_t start = 0;;) {
        const size_t comma = line.find(',', start);
        const std::string part = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (part.empty() || *end != '\0' || !std::isfinite(v)) return false;
        out->push_back(v);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out->size() >= lo && out->size() <= hi;
}

// A views file holds one short line per view, at most kMaxFrames of them; anything much larger is
// not a views file, and is refused before it is read.
constexpr size_t kMaxViewsFileBytes = size_t(16) << 20;

std::string readViewsText(const std::string& path) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) throw Error("option --views: " + path + ": " + problem);
    auto tooLarge = [&] {
        ::close(fd);
        throw Error("option --views: " + path + ": larger than " + std::to_string(kMaxViewsFileBytes >> 20) +
                    " MiB, which no list of " + std::to_string(kMaxFrames) + " views needs");
    };
    if (uint64_t(st.st_size) > kMaxViewsFileBytes) tooLarge();
    std::string text;
    char buf[1 << 16];
    while (true) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            ::close(fd);
            throw Error("option --views: cannot read '" + path + "'");
        }
        if (n == 0) break;
        text.append(buf, size_t(n));
        if (text.size() > kMaxViewsFileBytes) tooLarge();  // it grew after the fstat
    }
    ::close(fd);
    return text;
}

}  // namespace

std::vector<ViewSpec> readViewsFile(const std::string& path, const ViewSpec& base) {
    std::istringstream in(readViewsText(path));
    std::vector<ViewSpec> out;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        line = trim(line);
        if (line.empty() || line[0] == '#') continue;
        const std::string where = path + " line " + std::to_string(number);
        std::vector<double> v;
        if (!finiteNumbers(line, 2, 3, &v))
            throw Error("option --views: " + where + ": '" + line + "' is neither AZ,EL nor X,Y,Z");
        ViewSpec view = base;
        view.use_direction = v.size() == 3;
        if (view.use_direction) {
            if (v[0] == 0 && v[1] == 0 && v[2] == 0) throw Error("option --views: " + where + ": the direction is zero");
            view.direction = {v[0], v[1], v[2]};
        } else {
            view.azimuth_deg = v[0], view.elevation_deg = v[1];
        }
        out.push_back(view);
        if (out.size() > size_t(kMaxFrames))
            throw Error("option --views: " + path + " has more than " + std::to_string(kMaxFrames) + " views");
    }
    if (out.empty()) throw Error("option --views: " + path + " holds no view");
    return out;
}

void checkFramePattern(const std::string& pattern, const std::string& option) {
    int conversions = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            ++i;
            continue;
        }
        size_t j = i + 1;
        if (j < pattern.size() && pattern[j] == '0') ++j;
        while (j < pattern.size() && j - i <= 3 && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
        if (j >= pattern.size() || pattern[j] != 'd')
            throw Error("option " + option + ": '" + pattern + "' has a % that is not %d, %0Nd or %%");
        ++conversions;
        i = j;
    }
    if (conversions != 1)
        throw Error("option " + option + ": for a sequence of images, '" + pattern + "' needs exactly one %d (or %0Nd) for the frame number; it has " +
                    std::to_string(conversions));
}

std::string frameFileName(const std::string& pattern, int frame) {
    char name[4096];
    const int n = std::snprintf(name, sizeof name, pattern.c_str(), frame);  // checked by checkFramePattern
    if (n < 0 || size_t(n) >= sizeof name) throw Error("the file name pattern '" + pattern + "' gives a name too long");
    return name;
}

namespace {

// A perspective view's eye turned by deg degrees about the vertical (+z, the azimuth's axis)
// through its look-at point: a perspective turntable orbits the eye, as an orthographic one
// turns the azimuth.
std::array<double, 3> turnedEye(const ViewSpec& view, double deg) {
    const double a = deg * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
    const double dx = view.eye[0] - view.look_at[0], dy = view.eye[1] - view.look_at[1];
    return {view.look_at[0] + c * dx - s * dy, view.look_at[1] + s * dx + c * dy, view.eye[2]};
}

}  // namespace

std::vector<Frame> expandFrames(const FrameSequence& options, const ViewSpec& base_view) {
    if (options.turntable > 0 && !options.views_file.empty())
        throw Error("options --turntable and --views both give the views: use one");
    if (options.turntable > 0 && base_view.use_direction)
        throw Error("option --turntable turns the azimuth of --view; it cannot turn --view-dir");
    std::vector<ViewSpec> views;
    if (!options.views_file.empty()) views = readViewsFile(options.views_file, base_view);
    if (options.turntable > 0) {
        for (int k = 0; k < options.turntable; ++k) {
            ViewSpec v = base_view;
            v.azimuth_deg = base_view.azimuth_deg + 360.0 * k / options.turntable;
            if (base_view.perspective && k > 0) v.eye = turnedEye(base_view, 360.0 * k / options.turntable);
            views.push_back(v);
        }
    }
    if (views.empty()) views.push_back(base_view);
    std::vector<double> isovalues = options.isovalues;
    if (isovalues.empty()) isovalues.push_back(NAN);
    if (double(views.size()) * double(isovalues.size()) > kMaxFrames)
        throw Error(std::to_string(views.size()) + " views times " + std::to_string(isovalues.size()) +
                    " isovalues make more than " + std::to_string(kMaxFrames) + " frames");
    std::vector<Frame> frames;
    for (size_t i = 0; i < isovalues.size(); ++i)
        for (size_t v = 0; v < views.size(); ++v) {
            Frame f;
            f.number = int(frames.size());
            f.view_index = int(v), f.iso_index = int(i);
            f.view = views[v];
            f.iso = isovalues[i];
            frames.push_back(f);
        }
    return frames;
}

FrameWriter::~FrameWriter() {
    if (pending_.valid()) pending_.wait();  // a write's exception is dropped: another is on its way
}

void FrameWriter::start(std::function<void()> write) {
    wait();
    pending_ = std::async(std::launch::async, [write = std::move(write)] {
        const auto t0 = std::chrono::steady_clock::now();
        write();
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
}

double FrameWriter::wait() {
    if (!pending_.valid()) return 0;
    return pending_.get();
}

}  // namespace isoplane
