// SPDX-License-Identifier: BSD-3-Clause
// isoview: a page on 127.0.0.1 that turns a volume's isosurface and slides its isovalue, every
// image rendered as isorender renders it (tools/isoview_session.h). docs/guide/viewer.md.
#include <httplib.h>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/parallel.h"
#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "render/camera/camera.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/isoview_frames.h"
#include "tools/isoview_page.h"
#include "tools/isoview_scene.h"
#include "tools/isoview_session.h"
#include "common/json.h"
#include "tools/render_args.h"

extern char** environ;

using namespace isoplane;
using namespace isoplane::viewer;

namespace {

constexpr size_t kMaxTarget = 4096;          // request line's target, bytes
constexpr size_t kMaxParams = 64;
constexpr int kHistogramBins = 256;

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// 32 random bytes from the kernel as 64 hex digits: the URL's access token.
std::string randomToken() {
    unsigned char bytes[32];
    const int fd = ::open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::read(fd, bytes, sizeof bytes) != ssize_t(sizeof bytes)) throw Error("cannot read /dev/urandom");
    ::close(fd);
    std::string out;
    for (unsigned char b : bytes) {
        const char* hex = "0123456789abcdef";
        out += hex[b >> 4];
        out += hex[b & 15];
    }
    return out;
}

// Equal without an early exit, so that the time taken tells nothing about the token.
bool sameToken(const std::string& given, const std::string& token) {
    if (given.size() != token.size()) return false;
    unsigned char diff = 0;
    for (size_t i = 0; i < token.size(); ++i) diff |= static_cast<unsigned char>(given[i] ^ token[i]);
    return diff == 0;
}

std::string percentEncode(const std::string& text) {
    std::string out;
    for (unsigned char ch : text) {
        if ((ch >= '0' && ch <= '9') || (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
            std::string("-_.~").find(char(ch)) != std::string::npos) {
            out += char(ch);
        } else {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", unsigned(ch));
            out += buf;
        }
    }
    return out;
}

// What the volume holds, computed once after loading.
struct VolumeFacts {
    double lo = 0, hi = 0;
    bool has_samples = false;
    std::vector<uint64_t> counts;  // kHistogramBins bins over lo..hi, NaN left out
};

// progress: the share of the samples counted, for the page's load indicator.
template <class T>
void countSamples(const Volume& v, VolumeFacts& f, std::atomic<double>& progress) {
    const T* s = v.as<T>();
    const size_t n = v.voxelCount();
    const double width = f.hi > f.lo ? f.hi - f.lo : 1.0;
    const double per = double(kHistogramBins) / width;
    for (size_t start = 0; start < n; start += size_t(1) << 22) {
        const size_t end = std::min(n, start + (size_t(1) << 22));
        for (size_t i = start; i < end; ++i) {
            const double x = double(s[i]);
            if (std::isnan(x)) continue;
            const int b = int((x - f.lo) * per);
            ++f.counts[size_t(std::min(std::max(b, 0), kHistogramBins - 1))];
        }
        progress = double(end) / double(n);
    }
}

VolumeFacts volumeFacts(const Volume& v, std::atomic<double>& progress) {
    VolumeFacts f;
    f.counts.assign(kHistogramBins, 0);
    f.has_samples = sampleRange(v, &f.lo, &f.hi);
    if (!f.has_samples) return f;
    visitScalar(v.type, [&](auto tag) { countSamples<typename decltype(tag)::type>(v, f, progress); });
    return f;
}

// The volume, its tables and three renderers: one for frames while the user moves (kept surface
// cells of the isovalue being turned), one for the moving frames of a scene drawn by its own
// pipeline, from the coarse volume (tools/isoview_scene.h coarseVolume), one for the images at
// rest. Only the frame worker renders; the rest is read by the request threads once `ready` is set.
class Viewer {
public:
    explicit Viewer(Startup startup) : startup_(std::move(startup)) {}

    const Startup& startup() const { return startup_; }
    bool ready() const { return ready_; }
    std::string failure() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return failure_;
    }
    void load();
    std::string infoJson() const;
    std::string histogramJson() const;
    // Throws BadRequest for an image the viewer does not serve (checkScene).
    void checkRequest(const RenderCommand& c) const { checkScene(c, volume_.dims, volume_.spacing); }
    FrameResult render(const RenderCommand& c, bool interactive);

private:
    // A renderer, kept for every image of its kind whatever the options (a reused Renderer
    // draws what a fresh one does), and the isovalue-and-pipeline key whose surface cells it
    // keeps: they do not depend on the view or the scale.
    struct Pipeline {
        std::unique_ptr<Renderer> renderer;
        Image image;
        std::string last_key;   // of its last render
        std::string cells_key;  // the surface cells it keeps; empty: none
    };
    Pipeline& pipelineFor(const RenderCommand& c, Pipeline& p, std::string* key);
    // opt turned into the coarse volume's when a moving frame is drawn from it.
    bool drawCoarse(RenderOptions& opt, bool interactive);
    const Table& table(const RenderCommand& c);
    void setStatus(const std::string& s) {
        std::lock_guard<std::mutex> lock(mutex_);
        status_ = s;
    }

    Startup startup_;
    std::vector<SceneRefusal> refusals_;  // set before ready_
    Volume volume_;
    VolumeFacts facts_;
    double load_s_ = 0;
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
    std::atomic<bool> ready_{false};
    std::atomic<double> progress_{-1};  // of the scan of the samples; negative: not started
    mutable std::mutex mutex_;
    std::string failure_, status_ = "loading";
    std::map<std::string, Table> tables_;
    Pipeline moving_, resting_, coarse_moving_;
    Volume coarse_;  // made with the first frame that is drawn from it
    bool coarse_made_ = false;
    // The last image at rest whose surface cells are not kept yet: collected when idle, so that
    // turning it from there reads them.
    std::unique_ptr<RenderCommand> uncollected_;
    Image scratch_;
    std::string too_many_cells_key_;

public:
    void collectWhenIdle();
};

void Viewer::load() {
    try {
        const auto t0 = std::chrono::steady_clock::now();
        const RenderCommand first = parseRenderCommand(startup_.input, startup_.fixed);
        volume_ = loadVolumeOrBuiltin(startup_.input, first.load);
        setStatus("scanning the samples");
        facts_ = volumeFacts(volume_, progress_);
        if (!facts_.has_samples) throw Error(startup_.input + ": every sample is NaN: there is no isosurface to show");
        load_s_ = secondsSince(t0);
        setStatus("opening the table");
        table(first);  // opened (or built) before the page may ask for a frame
        refusals_ = sceneRefusals(startup_.fixed);
        setStatus("ready");
        ready_ = true;
    } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        failure_ = e.what();
    }
}

const Table& Viewer::table(const RenderCommand& c) {
    const std::string path = c.table.path();
    auto it = tables_.find(path);
    if (it != tables_.end()) return it->second;
    const int threads = c.opt.threads > 0 ? c.opt.threads : defaultThreadCount();
    c.table.ensureBuilt(threads, [this](const std::string& p) { setStatus("building the table " + p); });
    Table t = c.table.open();
    setStatus("ready");
    return tables_.emplace(path, std::move(t)).first->second;
}

// The layers' isovalues, for the key of the surface cells a renderer keeps. Not their opacities,
// the cut-aways or the camera: the cells do not depend on them, and whether the renderer keeps
// cells for such a frame is its own decision (it reports surface_cells_kept "off" when it keeps none).
std::string layersKey(const RenderOptions& opt) {
    std::string key;
    for (const SurfaceLayer& l : opt.surfaces) key += "|s" + json::shortestNumber(l.iso);
    return key;
}

Viewer::Pipeline& Viewer::pipelineFor(const RenderCommand& c, Pipeline& p, std::string* key) {
    *key = json::shortestNumber(c.opt.iso) + "|" + c.table.path() + "|" + quantModeName(c.opt.quant) +
           compositeModeName(c.opt.composite) + normalSourceName(c.opt.normals) + layersKey(c.opt);
    if (!p.renderer) p.renderer = std::make_unique<Renderer>(&p == &coarse_moving_ ? coarse_ : volume_);
    return p;
}

bool Viewer::drawCoarse(RenderOptions& opt, bool interactive) {
    // The paper's pipeline moves the plain surface fast enough from the whole volume.
    if (!interactive || effectiveCompositeMode(opt) == CompositeMode::Add) return false;
    if (!coarse_made_) coarse_ = coarseVolume(volume_), coarse_made_ = true;
    if (coarse_.dims[0] == 0) return false;
    RenderOptions coarse = opt;
    if (!coarseOptions(coarse, coarse_.dims)) return false;
    opt = coarse;
    return true;
}

void Viewer::collectWhenIdle() {
    if (!uncollected_) return;
    const std::unique_ptr<RenderCommand> c = std::move(uncollected_);
    std::string key;
    Pipeline& p = pipelineFor(*c, resting_, &key);
    if (p.cells_key == key) return;
    RenderOptions opt = c->opt;
    opt.table_name = c->table.path();
    opt.keep_surface_cells = true;
    RenderStats st;
    p.renderer->render(table(*c), opt, scratch_, &st);
    p.cells_key = std::string(st.surface_cells_kept) == "built" ? key : "";
    if (p.cells_key.empty()) too_many_cells_key_ = key;  // more than the renderer keeps: do not retry
}

FrameResult Viewer::render(const RenderCommand& c, bool interactive) {
    FrameResult out;
    const Table& t = table(c);
    RenderOptions opt = c.opt;
    opt.table_name = c.table.path();
    const bool coarse = drawCoarse(opt, interactive);
    std::string key;
    Pipeline& p = pipelineFor(c, coarse ? coarse_moving_ : interactive ? moving_ : resting_, &key);
    // Surface cells, once kept, make the next views of an isovalue cost a fraction of a scan, with
    // the same pixels (render/renderer.h); collecting them costs more than a plain render. While
    // moving they are collected by the second frame of an isovalue; at rest by collectWhenIdle.
    opt.keep_surface_cells = key == p.cells_key || (interactive && key == p.last_key);
    p.last_key = key;
    RenderStats st;
    try {
        p.renderer->render(t, opt, p.image, &st);
    } catch (const Error& e) {
        throw BadRequest(e.what());
    }
    const std::string kept = st.surface_cells_kept;
    p.cells_key = kept == "built" || kept == "reused" ? key : "";
    // Collected when the user turned this isovalue just before (they will likely turn it again);
    // not after a new isovalue, whose collection would delay the next one.
    const std::string iso_key = json::shortestNumber(c.opt.iso) + "|";
    const bool turned = moving_.last_key.rfind(iso_key, 0) == 0 || coarse_moving_.last_key.rfind(iso_key, 0) == 0;
    if (!interactive && turned && p.cells_key.empty() && key != too_many_cells_key_) uncollected_ = std::make_unique<RenderCommand>(c);
    const auto t0 = std::chrono::steady_clock::now();
    out.body = [&] {
        const std::vector<uint8_t> png = pngBytes(p.image, c.bits, c.have_background ? c.background : nullptr);
        return std::string(png.begin(), png.end());
    }();
    const double encode_s = secondsSince(t0);
    json::Object extra(json::Spacing::Compact);
    extra.add("pipeline", interactive ? "moving" : "resting").add("coarse", coarse)
        .add("composite", compositeModeName(effectiveCompositeMode(opt)))
        .add("encode_s", encode_s, "%.6f")
        .add("png_bytes", (unsigned long long)out.body.size());
    out.stats = statsJson(st, extra);
    out.content_type = "image/png";
    out.command = shellCommand(startup_.input, coarse ? coarseArgs(c.args, opt) : c.args, "isoview.png");
    return out;
}

std::string Viewer::infoJson() const {
    json::Object o(json::Spacing::Compact);
    std::string status;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        status = failure_.empty() ? status_ : "failed: " + failure_;
    }
    o.add("input", startup_.input).add("ready", bool(ready_)).add("status", status)
        .add("elapsed_s", secondsSince(started_), "%.3f");
    if (progress_ >= 0 && !ready_) o.add("progress", progress_.load(), "%.3f");
    struct stat st;
    if (::stat(startup_.input.c_str(), &st) == 0) o.add("file_bytes", (unsigned long long)st.st_size);
    std::vector<std::string> fixed, initial;
    for (const std::string& a : startup_.fixed) fixed.push_back(json::quote(a));
    for (const auto& [k, v] : startup_.initial) initial.push_back(json::array({json::quote(k), json::quote(v)}));
    o.addJson("fixed_args", json::array(fixed)).addJson("initial", json::array(initial));
    if (!ready_) return o.text();
    const Volume& v = volume_;
    o.addJson("dims", json::array({std::to_string(v.dims[0]), std::to_string(v.dims[1]), std::to_string(v.dims[2])}))
        .addJson("spacing", json::array({json::shortestNumber(v.spacing[0]), json::shortestNumber(v.spacing[1]),
                                         json::shortestNumber(v.spacing[2])}))
        .add("type", scalarTypeName(v.type)).add("bytes", (unsigned long long)v.byteCount()).add("mapped", v.mapped)
        .addJson("range", json::array({json::shortestNumber(facts_.lo), json::shortestNumber(facts_.hi)}))
        .add("default_iso", json::shortestNumber(0.5 * (facts_.lo + facts_.hi)))
        .add("value_scale", v.value_scale).add("value_offset", v.value_offset)
        .add("load_s", load_s_, "%.3f").add("table_given", std::find(startup_.fixed.begin(), startup_.fixed.end(),
                                                                      "--table") != startup_.fixed.end());
    json::Object choices(json::Spacing::Compact);
    auto names = [](int count, auto name_of) {
        std::vector<std::string> out;
        for (int i = 0; i < count; ++i) out.push_back(json::quote(name_of(i)));
        return json::array(out, json::Spacing::Compact);
    };
    choices.addJson("r", names(kMaxRange - kMinRange + 1, [](int i) { return std::to_string(kMinRange + i); }))
        .addJson("method", names(kMethodCount, [](int i) { return std::string(methodName(Method(i))); }))
        .addJson("quant", names(cli::kQuantModeCount, [](int i) { return std::string(quantModeName(QuantMode(i))); }))
        .addJson("composite", names(cli::kCompositeModeCount,
                                    [](int i) { return std::string(compositeModeName(CompositeMode(i))); }))
        .addJson("normals", names(cli::kNormalSourceCount,
                                  [](int i) { return std::string(normalSourceName(NormalSource(i))); }));
    o.addJson("choices", choices.text()).addJson("refusals", refusalsJson(refusals_))
        .add("max_surfaces", (unsigned long long)kMaxSurfaces).add("max_clips", (unsigned long long)Cutaway::kMaxPlanes);
    return o.text();
}

std::string Viewer::histogramJson() const {
    std::vector<std::string> counts;
    for (uint64_t c : facts_.counts) counts.push_back(std::to_string(c));
    json::Object o(json::Spacing::Compact);
    o.add("lo", facts_.lo).add("hi", facts_.hi).add("bins", kHistogramBins).addJson("counts", json::array(counts, json::Spacing::Compact));
    return o.text();
}

void setCommonHeaders(httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("X-Frame-Options", "DENY");
}

void reply(httplib::Response& res, int status, const std::string& text) {
    res.status = status;
    res.set_content(text + "\n", "text/plain; charset=utf-8");
}

// Every request: bounded, GET or HEAD, with the token; otherwise answered here.
httplib::Server::HandlerResponse screen(const std::string& token, const httplib::Request& req, httplib::Response& res) {
    setCommonHeaders(res);
    if (req.target.size() > kMaxTarget) {
        reply(res, 400, "request target longer than " + std::to_string(kMaxTarget) + " bytes");
        return httplib::Server::HandlerResponse::Handled;
    }
    const std::string given = req.has_param("token") ? req.get_param_value("token") : req.get_header_value("X-Isoview-Token");
    if (!sameToken(given, token)) {
        reply(res, 403, "forbidden: open the URL isoview printed, with its token");
        return httplib::Server::HandlerResponse::Handled;
    }
    if (req.method != "GET" && req.method != "HEAD") {
        reply(res, 405, "only GET is served");
        return httplib::Server::HandlerResponse::Handled;
    }
    if (req.params.size() > kMaxParams || req.params.count("token") > 1) {
        reply(res, 400, "too many parameters");
        return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
}

// The tab's id and frame number of a /frame request; BadRequest when missing or malformed.
void frameIdentity(const httplib::Request& req, std::string* client, uint64_t* seq, bool* moving) {
    if (req.params.count("client") != 1 || req.params.count("seq") != 1 || req.params.count("moving") > 1)
        throw BadRequest("give client and seq once each");
    *client = req.get_param_value("client");
    if (client->empty() || client->size() > 40 ||
        client->find_first_not_of("0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_-") != std::string::npos)
        throw BadRequest("client: 1 to 40 characters of [0-9A-Za-z_-]");
    try {
        *seq = cli::parseCount("seq", req.get_param_value("seq"), 0, uint64_t(1) << 53);
    } catch (const Error& e) {
        throw BadRequest(e.what());
    }
    const std::string m = req.has_param("moving") ? req.get_param_value("moving") : "0";
    if (m != "0" && m != "1") throw BadRequest("moving: give 0 or 1");
    *moving = m == "1";
}

void serveFrame(Viewer& viewer, FrameWorker& worker, const httplib::Request& req, httplib::Response& res) {
    std::string client;
    uint64_t seq = 0;
    bool moving = false;
    RenderCommand command;
    try {
        frameIdentity(req, &client, &seq, &moving);
        const Query query = parseQuery(req.target, kMaxParams);
        std::vector<std::string> args = viewer.startup().fixed;
        const std::vector<std::string> page = pageArguments(query, {"token", "client", "seq", "moving"});
        args.insert(args.end(), page.begin(), page.end());
        command = parseRenderCommand(viewer.startup().input, args);
        if (!viewer.ready()) return reply(res, 503, "the volume is not loaded yet");
        viewer.checkRequest(command);
    } catch (const BadRequest& e) {
        return reply(res, 400, e.what());
    }
    FrameRequest request;
    request.client = client;
    request.seq = seq;
    request.render = [&viewer, command, moving] {
        try {
            return viewer.render(command, moving);
        } catch (const BadRequest& e) {
            FrameResult r;
            r.status = 400;
            r.body = e.what();
            return r;
        }
    };
    const FrameResult r = worker.submit(std::move(request));
    res.status = r.status;
    res.set_header("X-Isoview-Seq", std::to_string(seq));
    if (r.status == 409) {  // superseded or stale: no content, which browsers do not log as an error
        res.status = 204;
        res.set_header("X-Isoview-Dropped", r.body);
        return;
    }
    if (r.status != 200) return reply(res, r.status, r.body);
    res.set_header("X-Isoview-Stats", r.stats);
    res.set_header("X-Isoview-Command", percentEncode(r.command));
    res.set_content(r.body, r.content_type.c_str());
}

void servePage(const std::string& token, const httplib::Request& req, httplib::Response& res) {
    const PageFile* f = findPageFile(req.path == "/" ? "/index.html" : req.path);
    if (!f) return reply(res, 404, "not found");
    std::string body(reinterpret_cast<const char*>(f->data), f->size);
    if (std::string(f->content_type).rfind("text/html", 0) == 0) {
        for (size_t at; (at = body.find("__ISOVIEW_TOKEN__")) != std::string::npos;) body.replace(at, 17, token);
        res.set_header("Content-Security-Policy",
                       "default-src 'self'; img-src 'self' blob: data:; connect-src 'self'; frame-ancestors 'none'");
    }
    res.set_content(body, f->content_type);
}

void addRoutes(httplib::Server& server, Viewer& viewer, FrameWorker& worker, const std::string& token) {
    server.set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
        return screen(token, req, res);
    });
    server.Get("/frame", [&viewer, &worker](const httplib::Request& req, httplib::Response& res) {
        serveFrame(viewer, worker, req, res);
    });
    server.Get("/info", [&viewer](const httplib::Request&, httplib::Response& res) {
        res.set_content(viewer.infoJson(), "application/json");
    });
    server.Get("/histogram", [&viewer](const httplib::Request&, httplib::Response& res) {
        if (!viewer.ready()) return reply(res, 503, "the volume is not loaded yet");
        res.set_content(viewer.histogramJson(), "application/json");
    });
    server.Get(R"(/[A-Za-z0-9_.\-]*)", [token](const httplib::Request& req, httplib::Response& res) {
        servePage(token, req, res);
    });
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
        setCommonHeaders(res);
        if (res.body.empty()) res.set_content("error " + std::to_string(res.status) + "\n", "text/plain");
    });
    server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        reply(res, 500, "internal error");
    });
}

int bindPort(httplib::Server& server, const Startup& s) {
    if (s.port_given && s.port == 0) return server.bind_to_any_port("127.0.0.1");
    for (int k = 0; k < (s.port_given ? 1 : 20) && s.port + k <= 65535; ++k)
        if (server.bind_to_port("127.0.0.1", s.port + k)) return s.port + k;
    return -1;
}

// The desktop's browser, where there is a desktop; its output and failure are not ours.
void openBrowser(const std::string& url) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    std::string name = "xdg-open", arg = url;
    char* argv[] = {name.data(), arg.data(), nullptr};
    pid_t pid;
    if (posix_spawnp(&pid, "xdg-open", &actions, nullptr, argv, environ) == 0) std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();
    posix_spawn_file_actions_destroy(&actions);
}

int run(int argc, char** argv) {
    Startup startup;
    if (!parseStartup(argc, argv, &startup)) return 0;
    // Ctrl-C, SIGTERM and a failed load (SIGUSR1) are taken by sigwait below, on this thread only.
    sigset_t stops;
    sigemptyset(&stops);
    for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&stops, s);
    pthread_sigmask(SIG_BLOCK, &stops, nullptr);
    signal(SIGPIPE, SIG_IGN);
    const std::string token = randomToken();
    Viewer viewer(startup);
    FrameWorker worker;
    httplib::Server server;
    server.new_task_queue = [] { return new httplib::ThreadPool(16); };
    server.set_payload_max_length(4096);
    server.set_read_timeout(5, 0);
    server.set_keep_alive_max_count(1000);
    server.set_tcp_nodelay(true);
    addRoutes(server, viewer, worker, token);
    worker.setIdleTask([&viewer] { viewer.collectWhenIdle(); }, std::chrono::milliseconds(150));
    const int port = bindPort(server, startup);
    if (port < 0) throw Error("cannot listen on 127.0.0.1:" + std::to_string(startup.port) + (startup.port_given ? "" : " or the next 19 ports"));
    std::atomic<bool> listen_returned{false};
    std::thread listener([&server, &listen_returned] {
        server.listen_after_bind();
        listen_returned = true;
    });
    // httplib's stop() does nothing until listen has begun (is_running): a stop that came first
    // (a load failing at once) would leave the listener in accept for ever. Wait for it.
    while (!server.is_running() && !listen_returned) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const std::string url = "http://127.0.0.1:" + std::to_string(port) + "/?token=" + token;
    std::printf("%s\n", url.c_str());
    std::fflush(stdout);
    if (!startup.quiet) std::fprintf(stderr, "isoview: serving %s on 127.0.0.1:%d; Ctrl-C stops it\n", startup.input.c_str(), port);
    if (startup.open_browser) openBrowser(url);
    std::atomic<bool> loaded{false};
    std::thread loader([&viewer, &loaded] {
        viewer.load();
        loaded = true;
        if (!viewer.ready()) kill(getpid(), SIGUSR1);
    });
    int sig = 0;
    sigwait(&stops, &sig);
    server.stop();
    worker.stop();
    listener.join();
    if (!loaded) {  // a load cannot be interrupted: leave without waiting for it
        if (!startup.quiet) std::fprintf(stderr, "isoview: stopped while loading\n");
        std::fflush(nullptr);
        std::_Exit(0);
    }
    loader.join();
    if (sig == SIGUSR1) throw Error(viewer.failure());
    if (!startup.quiet) std::fprintf(stderr, "isoview: stopped\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("isoview");
    return cli::runTool("isoview", argc, argv, run);
}
