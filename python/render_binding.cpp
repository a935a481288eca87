// SPDX-License-Identifier: BSD-3-Clause
// isoplane.render and isoplane.reference: isorender's renderer (render/renderer.h) and isoref's
// reference ray caster (render/reference/reference.h) on a numpy array or a volume file, with the
// same defaults as the tools, so that the same settings give the same float image bit for bit.
#include "python/bindings.h"

#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "common/json.h"
#include "common/parallel.h"
#include "render/reference/reference.h"
#include "render/renderer.h"
#include "render/table_answers.h"
#include "runtime/isoplane.h"
#include "tablegen/generate.h"
#include "tools/table_locator.h"

namespace isoplane {
namespace python {
namespace {

// The view, lights and colour isorender and isoref share (tools/render_cli.h), from keywords.
struct Scene {
    ViewSpec view;
    Lighting lighting;
};

std::vector<double> numbers(py::handle obj, const char* name, size_t lo, size_t hi) {
    std::vector<double> v;
    try {
        v = obj.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(name) + " must be a sequence of numbers");
    }
    if (v.size() < lo || v.size() > hi)
        throw py::value_error(std::string(name) + " needs " + std::to_string(lo) +
                              (hi != lo ? " to " + std::to_string(hi) : std::string()) + " numbers, got " +
                              std::to_string(v.size()));
    for (double x : v)
        if (!std::isfinite(x)) throw py::value_error(std::string(name) + ": " + std::to_string(x) + " is not a finite number");
    return v;
}

// size=(W, H) and frame="box" | "sphere" (render/view.h) into view.
void framingArgs(py::handle size, py::handle frame, double scale, ViewSpec& view) {
    if (!size.is_none()) {
        const std::vector<double> wh = numbers(size, "size", 2, 2);
        for (double x : wh)
            if (!(x >= 1 && x <= 32768 && x == std::floor(x)))
                throw py::value_error("size is (width, height), whole numbers of pixels in 1..32768");
        if (scale != 1.0) throw py::value_error("give size or scale, not both: size fits the volume to the image");
        view.width = int(wh[0]), view.height = int(wh[1]);
    }
    if (frame.is_none()) return;
    const std::string name = py::str(frame).cast<std::string>();
    if (name != "box" && name != "sphere")
        throw py::value_error("frame must be 'box' (the volume's box, the default) or 'sphere' (its bounding sphere: "
                              "every view the same size), not '" + name + "'");
    view.framing = name == "box" ? ViewSpec::Framing::Box : ViewSpec::Framing::Sphere;
}

Scene sceneArgs(py::handle view, py::handle view_dir, double scale, py::handle size, py::handle frame,
                py::handle lights, bool headlight, py::handle color) {
    Scene s;
    if (!view_dir.is_none()) {
        const std::vector<double> d = numbers(view_dir, "view_dir", 3, 3);
        s.view.use_direction = true;
        s.view.direction = {d[0], d[1], d[2]};
    } else {
        const std::vector<double> v = numbers(view, "view", 2, 2);
        s.view.azimuth_deg = v[0], s.view.elevation_deg = v[1];
    }
    if (!(scale >= 1e-3) || !std::isfinite(scale)) throw py::value_error("scale must be at least 0.001 pixels per voxel spacing");
    s.view.scale = scale;
    framingArgs(size, frame, scale, s.view);
    if (!color.is_none()) {
        const std::vector<double> c = numbers(color, "color", 3, 3);
        for (double x : c)
            if (x < 0 || x > 1) throw py::value_error("color components must lie in 0..1");
        s.lighting.surface = {c[0], c[1], c[2]};
    }
    // As isorender's --light: the lights replace the default headlight; headlight adds it back.
    if (!lights.is_none()) {
        std::vector<DirectionalLight> list;
        for (py::handle item : lights) {
            const std::vector<double> v = numbers(item, "each light", 3, 6);
            if (v.size() != 3 && v.size() != 6) throw py::value_error("each light is (x, y, z) or (x, y, z, r, g, b)");
            const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (!(len > 0)) throw py::value_error("a light's direction must not be zero");
            DirectionalLight light;
            light.headlight = false;
            light.to_light = {v[0] / len, v[1] / len, v[2] / len};
            if (v.size() == 6) light.color = {v[3], v[4], v[5]};
            list.push_back(light);
        }
        if (!list.empty()) {
            s.lighting.lights = list;
            if (headlight) s.lighting.lights.push_back(DirectionalLight{{0, 0, 1}, {1, 1, 1}, true});
        }
    }
    return s;
}

int threadsArg(int threads) {
    if (threads < 0 || threads > 256) throw py::value_error("threads must be 0 (every core) or 1..256");
    return threads;
}

py::object parseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// A real figure as --stats writes it (through its row's format), None when not finite.
py::object statReal(const StatField& f, double value) {
    const std::string text = json::number(value, f.format);
    if (text == "null") return py::none();
    return py::float_(std::strtod(text.c_str(), nullptr));
}

// isorender's --stats line as a dict, key for key and value for value, from the statistics' list.
py::dict statsDict(const RenderStats& st) {
    py::dict out;
    forEachListedStat(st, [&out](const StatField& f, const auto& value) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same<T, double>::value) {
            out[f.name] = statReal(f, value);
        } else if constexpr (std::is_same<T, int64_t>::value) {
            out[f.name] = value < 0 ? py::object(py::none()) : py::object(py::int_(value));
        } else {
            out[f.name] = py::cast(value);
        }
    });
    return out;
}

// The table to render with: `table` (an isoplane.Table or a path) or the standard one for r,
// method and level in `tables`, generated there first when it is missing, as isorender does.
struct TableChoice {
    std::shared_ptr<const Table> owned;
    const Table* table = nullptr;
    std::string name;
};

// The last table a Renderer drew with, kept so that the next image of the same table finds its
// intensity-table entries still valid (the renderer recognises the table by its address).
struct KeptTable {
    std::mutex lock;
    std::string path;
    std::shared_ptr<const Table> table;
};

std::shared_ptr<const Table> openTable(const std::string& path, KeptTable* kept) {
    if (kept) {
        std::lock_guard<std::mutex> hold(kept->lock);
        if (kept->table && kept->path == path) return kept->table;
    }
    auto table = std::make_shared<const Table>(Table::open(path, Verify::Structure));
    if (kept) {
        std::lock_guard<std::mutex> hold(kept->lock);
        kept->path = path;
        kept->table = table;
    }
    return table;
}

// The installed share/isoplane/tables folder of the package this module belongs to
// (isoplane/_paths.py); "" for the bare module, which has none.
std::string installedTablesOfPackage() {
    try {
        return py::module_::import("isoplane._paths").attr("installed_tables")().cast<std::string>();
    } catch (const py::error_already_set&) {
        return "";
    }
}

TableChoice chooseTable(py::handle table, py::handle r_arg, const std::string& method_name, py::handle level_arg,
                        py::handle tables, int threads, KeptTable* kept = nullptr) {
    TableChoice c;
    if (py::isinstance<Table>(table)) {
        c.table = &table.cast<const Table&>();
        c.name = "isoplane.Table";
    } else if (!table.is_none()) {
        c.name = py::str(py::module_::import("os").attr("fspath")(table)).cast<std::string>();
        py::gil_scoped_release release;
        c.owned = openTable(c.name, kept);
    } else {
        const int r = r_arg.is_none() ? 8 : r_arg.cast<int>();
        if (r < kMinRange || r > kMaxRange) throw py::value_error("r must be 2..10");
        Method method;
        if (!parseMethod(method_name, &method))
            throw py::value_error("unknown method '" + method_name + "' (all-voxels, edge-crossings, sans-clamped)");
        const double level = level_arg.is_none() ? midpointLevel(r) : level_arg.cast<double>();
        const std::string dir =
            tables.is_none()
                ? standardTableDir("", r, method, Scheme::Exact48, level, installedTablesOfPackage())
                : py::str(py::module_::import("os").attr("fspath")(tables)).cast<std::string>();
        py::gil_scoped_release release;
        c.name = ensureStandardTable(dir, r, method, Scheme::Exact48, level, threads > 0 ? threads : defaultThreadCount(),
                                     [](const std::string& path) {
                                         std::fprintf(stderr, "isoplane: building the missing table %s ...\n", path.c_str());
                                     });
        c.owned = openTable(c.name, kept);
    }
    if (c.owned) c.table = c.owned.get();
    if (!r_arg.is_none() && r_arg.cast<int>() != c.table->range())
        throw py::value_error("r = " + std::to_string(r_arg.cast<int>()) + " differs from the table " + c.name +
                              ", made for r = " + std::to_string(c.table->range()) + " (leave out r to use the table's)");
    return c;
}

// isoplane.Renderer: one volume and the renderer state kept between its images (the min-max
// blocks, the intensity table's pages, the image buffer), for sequences of views. The C++
// Renderer draws one image at a time, so its images are serialised by a mutex taken without the GIL.
struct PyRenderer {
    PyVolume volume;
    std::unique_ptr<Renderer> renderer;
    std::mutex busy;
    KeptTable table;
    explicit PyRenderer(PyVolume v) : volume(std::move(v)), renderer(std::make_unique<Renderer>(volume.volume)) {}
};

// RenderOptions from render()'s keywords, checked in the order isorender checks its options.
RenderOptions renderOptions(py::object iso, bool paper, py::object composite, py::object normals,
                            const std::string& quant, py::object refine, double clamp_step, py::object window) {
    RenderOptions opt;
    opt.iso = iso.is_none() ? NAN : iso.cast<double>();
    if (!iso.is_none() && !std::isfinite(opt.iso)) throw py::value_error("iso must be a finite number (None: the midpoint of the data range)");
    if (!parseQuantMode(quant.c_str(), &opt.quant)) throw py::value_error("unknown quant '" + quant + "' (cell, clamp, scale)");
    if (paper) opt.composite = CompositeMode::Add, opt.normals = NormalSource::Table;
    if (!composite.is_none()) {
        const std::string name = composite.cast<std::string>();
        if (!parseCompositeMode(name, &opt.composite)) throw py::value_error("unknown composite '" + name + "' (coverage, add)");
        if (paper && opt.composite != CompositeMode::Add) throw py::value_error("paper=True composites with 'add'");
    }
    if (!normals.is_none()) {
        const std::string name = normals.cast<std::string>();
        if (!parseNormalSource(name, &opt.normals))
            throw py::value_error("unknown normals '" + name + "' (central, gradient, table)");
        if (paper && opt.normals != NormalSource::Table) throw py::value_error("paper=True shades with the table's normals");
    }
    if (!refine.is_none()) {
        opt.refine = refine.cast<double>();
        if (!(opt.refine >= 0) || !std::isfinite(opt.refine)) throw py::value_error("refine must be a finite number >= 0");
    }
    opt.clamp_step = clamp_step;
    if (!window.is_none()) {
        const std::vector<double> w = numbers(window, "window", 2, 2);
        opt.window_lo = w[0], opt.window_hi = w[1];
    }
    return opt;
}

// Runs work on a thread of its own without the GIL while this thread watches it: every kPollMs it
// takes the GIL to run Python's signal handlers (so that Ctrl-C raises KeyboardInterrupt within
// about that time plus the work's next look at cancel) and to report fraction() to progress. An
// exception from either sets cancel, the work is waited for, and the exception is raised; else
// the work's own exception is rethrown, or progress gets 1.0.
constexpr int kPollMs = 20;

void runWatched(const std::function<void()>& work, const std::function<double()>& fraction, std::atomic<bool>& cancel,
                py::handle progress) {
    std::mutex lock;
    std::condition_variable finished;
    bool done = false;
    std::exception_ptr failure;
    std::unique_ptr<py::error_already_set> raised;  // by a signal handler or progress
    {
        py::gil_scoped_release release;
        std::thread worker([&] {
            try {
                work();
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard<std::mutex> hold(lock);
            done = true;
            finished.notify_all();
        });
        double reported = -1;
        std::unique_lock<std::mutex> wait(lock);
        while (!finished.wait_for(wait, std::chrono::milliseconds(kPollMs), [&] { return done; })) {
            if (raised) continue;
            wait.unlock();
            py::gil_scoped_acquire gil;
            try {
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                const double f = fraction();
                if (!progress.is_none() && f != reported) progress(reported = f);
            } catch (py::error_already_set& e) {
                raised = std::make_unique<py::error_already_set>(std::move(e));
                cancel = true;
            }
            wait.lock();
        }
        wait.unlock();
        worker.join();
    }
    if (raised) throw std::move(*raised);
    if (failure) std::rethrow_exception(failure);
    if (!progress.is_none()) progress(1.0);
}

// The image, watched by runWatched: with the kept renderer of an isoplane.Renderer, else a new one.
void renderWatched(PyRenderer* kept, const PyVolume& pv, const Table& table, RenderOptions opt, Image& image,
                   RenderStats* st, py::handle progress) {
    RenderControl control;
    opt.control = &control;
    runWatched(
        [&] {
            if (kept) {
                std::lock_guard<std::mutex> hold(kept->busy);
                kept->renderer->render(table, opt, image, st);
            } else {
                Renderer renderer(pv.volume);
                renderer.render(table, opt, image, st);
            }
        },
        [&] { return control.fraction(); }, control.cancel, progress);
}

void checkProgress(py::handle progress) {
    if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
        throw py::type_error("progress must be callable (it is called with the fraction done, 0..1)");
}

// An image without a surface cell: an error when every sample is NaN, else a warning.
void warnOfEmptyImage(const PyVolume& pv, const RenderStats& st) {
    double lo = 0, hi = 0;
    if (!sampleRange(pv.volume, &lo, &hi))
        throw Error(pv.volume.source + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    py::module_::import("warnings").attr("warn")(
        "no cell straddles the isovalue " + py::str(py::float_(st.iso)).cast<std::string>() + " (the samples lie in " +
        py::str(py::float_(pv.volume.physicalValue(lo))).cast<std::string>() + ".." +
        py::str(py::float_(pv.volume.physicalValue(hi))).cast<std::string>() + "); the image is empty");
}

py::object render(py::object volume_obj, py::object iso, py::object spacing, const std::string& axes, py::object table,
                  py::object r, const std::string& method, py::object level, py::object tables, bool paper,
                  py::object composite, py::object normals, const std::string& quant, py::object refine,
                  double clamp_step, py::object window, py::object view, py::object view_dir, double scale,
                  py::object size, py::object frame, py::object lights, bool headlight, py::object color, int threads,
                  bool skip, bool occlusion, bool keep_cells, bool straight_alpha, py::object progress, bool stats) {
    PyRenderer* kept = py::isinstance<PyRenderer>(volume_obj) ? &volume_obj.cast<PyRenderer&>() : nullptr;
    if (kept && (!spacing.is_none() || axes != "zyx"))
        throw py::value_error("an isoplane.Renderer keeps the spacing and axes it was made with");
    const PyVolume pv = kept ? kept->volume : toVolume(volume_obj, spacing, axes);
    RenderOptions opt = renderOptions(iso, paper, composite, normals, quant, refine, clamp_step, window);
    const Scene scene = sceneArgs(view, view_dir, scale, size, frame, lights, headlight, color);
    opt.view = scene.view;
    opt.lighting = scene.lighting;
    opt.threads = threadsArg(threads);
    checkProgress(progress);
    opt.skip = skip;
    opt.occlusion = occlusion;
    opt.keep_surface_cells = keep_cells && kept;  // a one-off renderer has no next image
    TableChoice chosen = chooseTable(table, r, method, level, tables, opt.threads, kept ? &kept->table : nullptr);
    opt.table_name = chosen.name;
    Image image;
    RenderStats st;
    const MemmapCheck memmap(pv);
    renderWatched(kept, pv, *chosen.table, opt, image, &st, progress);
    memmap.checkAgain();
    if (st.surface_cells == 0) warnOfEmptyImage(pv, st);
    const TableAnswerVerdict verdict = judgeTableAnswers(st, chosen.name, pv.volume.source);
    if (!verdict.failure.empty()) throw Error(verdict.failure);
    if (!verdict.warning.empty()) py::module_::import("warnings").attr("warn")(verdict.warning);
    if (straight_alpha) toStraightAlpha(image);
    py::array out = imageToArray(std::move(image), !straight_alpha);
    if (!stats) return out;
    return py::make_tuple(out, statsDict(st));
}

constexpr const char* kRenderDoc = R"doc(
Renders the isosurface iso of a volume with isoplane's renderer and returns the premultiplied
float RGBA image as an (H, W, 4) float32 array, row 0 at the top: the image isorender writes with
--raw-out for the same settings, bit for bit.

volume   numpy array indexed [z, y, x] (C order, used in place), an isoplane.Volume, an
         isoplane.Renderer (its state is reused: faster for a sequence of images), or a path
         (.nhdr, .nrrd, .nii, .nii.gz, .npy, FILE.h5:/dataset) or builtin:sphere[:N]
iso      isovalue in the volume's physical units (a NIfTI or DICOM file's scaling applied;
         a numpy array's own values); None: the midpoint of the data range
spacing  (sz, sy, sx) in the array's axis order; axes="xyz" for an array indexed [x, y, z]
table    an isoplane.Table or a table path; default the standard table for r (8), method
         ("edge-crossings") and level ((r-1)/2) in tables (default: $ISOPLANE_TABLES, else the
         user's ~/.local/share/isoplane/tables, then the installed share/isoplane/tables),
         built when missing (in the user's folder when tables is not given), as isorender does
paper    the paper's renderer (composite "add", normals "table"); default composite "coverage",
         normals "central"
quant "cell" | "clamp" | "scale", refine, clamp_step, window=(lo, hi): as isorender's options
view=(azimuth, elevation) degrees, view_dir=(x, y, z), scale (pixels per minimum spacing),
lights=[(x, y, z[, r, g, b]), ...], headlight, color=(r, g, b): as isorender's
size=(W, H)  the image's size in pixels, the volume fitted into it (isorender --size WxH;
         instead of scale)
frame    "box" (default: the volume's box fills the image) or "sphere" (its bounding sphere
         does: every view the same size, for turntables; isorender --frame)
threads  0: every core; skip, occlusion: empty-space skipping and occlusion culling
keep_cells  with an isoplane.Renderer: keep this isovalue's surface cells for its next images
         (several views of one isovalue; the first collects them, the later ones read them
         instead of the volume; the same images; docs/renderer.md "Sequences")
straight_alpha  return straight (not premultiplied) colour, clamped to 0..1, as matplotlib's
         imshow and PIL expect; the default premultiplied image is isorender's --raw-out
progress a callable, called with the fraction done (0..1) about every 20 ms and with 1.0 at the end
stats    also return isorender's --stats dict: (image, stats)
The GIL is released while rendering; Ctrl-C (KeyboardInterrupt) stops a render within about
20 ms plus a few blocks.)doc";

void bindRenderFunction(py::module_& m) {
    m.def("render", &render, py::arg("volume"), py::arg("iso") = py::none(), py::kw_only(),
          py::arg("spacing") = py::none(), py::arg("axes") = "zyx", py::arg("table") = py::none(),
          py::arg("r") = py::none(), py::arg("method") = "edge-crossings", py::arg("level") = py::none(),
          py::arg("tables") = py::none(), py::arg("paper") = false, py::arg("composite") = py::none(),
          py::arg("normals") = py::none(), py::arg("quant") = "cell", py::arg("refine") = py::none(),
          py::arg("clamp_step") = 1.0, py::arg("window") = py::none(), py::arg("view") = py::make_tuple(30.0, 20.0),
          py::arg("view_dir") = py::none(), py::arg("scale") = 1.0, py::arg("size") = py::none(),
          py::arg("frame") = py::none(), py::arg("lights") = py::none(),
          py::arg("headlight") = false, py::arg("color") = py::none(), py::arg("threads") = 0,
          py::arg("skip") = true, py::arg("occlusion") = true, py::arg("keep_cells") = false,
          py::arg("straight_alpha") = false, py::arg("progress") = py::none(), py::arg("stats") = false, kRenderDoc);
}

void bindRendererClass(py::module_& m) {
    py::class_<PyRenderer>(m, "Renderer", R"doc(
Renderer(volume, spacing=None, axes="zyx", mmap=False): a volume (as render() takes it; mmap as Volume's) with the renderer
state kept between its images: the min-max blocks, the intensity table's pages for an unchanged
view and lighting, the buffers. r.render(iso=None, **options) takes render()'s options and
returns what render() returns, bit for bit; a turntable of views costs the set-up once. One
image at a time per Renderer (calls from several threads wait for each other).)doc")
        .def(py::init([](py::object volume, py::object spacing, const std::string& axes, bool mmap) {
                 PyVolume pv = toVolume(volume, spacing, axes, mmap);
                 return std::make_unique<PyRenderer>(std::move(pv));
             }),
             py::arg("volume"), py::arg("spacing") = py::none(), py::arg("axes") = "zyx", py::arg("mmap") = false)
        .def(
            "render",
            [](py::object self, py::object iso, py::kwargs options) {
                return py::module_::import("isoplane").attr("render")(self, iso, **options);
            },
            py::arg("iso") = py::none(), "render(self, iso, **options): see isoplane.render")
        .def_property_readonly("volume", [](const PyRenderer& r) { return r.volume; });
}

py::object reference(py::object volume_obj, double iso, py::object spacing, const std::string& axes, int rays,
                     bool front_only, const std::string& normals, bool analytic, py::object view, py::object view_dir,
                     double scale, py::object size, py::object frame, py::object lights, bool headlight,
                     py::object color, int threads, bool straight_alpha, py::object progress, bool stats) {
    if (!std::isfinite(iso)) throw py::value_error("iso must be a finite number");
    ReferenceOptions opt;
    opt.iso = iso;
    opt.rays = rays;
    opt.front_only = front_only;
    if (normals == "trilinear")
        opt.normals = ReferenceNormals::Trilinear;
    else if (normals == "central")
        opt.normals = ReferenceNormals::CentralDifference;
    else
        throw py::value_error("normals must be 'trilinear' or 'central', not '" + normals + "'");
    if (analytic) {
        const std::string spec = py::isinstance<py::str>(volume_obj) ? volume_obj.cast<std::string>() : "";
        if (spec.rfind("builtin:sphere", 0) == 0)
            opt.surface = ReferenceSurface::AnalyticSphere;
        else if (spec.rfind("builtin:marschner-lobb", 0) == 0)
            opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
        else
            throw py::value_error("analytic=True needs volume 'builtin:sphere[:N]' or 'builtin:marschner-lobb[:N]'");
    }
    const Scene scene = sceneArgs(view, view_dir, scale, size, frame, lights, headlight, color);
    opt.view = scene.view;
    opt.lighting = scene.lighting;
    opt.threads = threadsArg(threads);
    checkProgress(progress);
    const PyVolume pv = toVolume(volume_obj, spacing, axes);
    Image image;
    ReferenceStats st;
    // The rows done, and a stop request the workers see after their next row (runTasks hands out
    // no row after an exception).
    std::atomic<bool> cancel{false};
    std::atomic<uint64_t> rows_done{0}, rows{0};
    opt.progress = [&](uint64_t done, uint64_t total) {
        rows = total;
        uint64_t seen = rows_done.load();  // workers finish rows out of order: keep the largest count
        while (seen < done && !rows_done.compare_exchange_weak(seen, done)) {
        }
        if (cancel.load(std::memory_order_relaxed)) throw Error("The reference render was cancelled.");
    };
    const MemmapCheck memmap(pv);
    runWatched([&] { image = renderReference(pv.volume, opt, &st); },
               [&] { return rows.load() ? double(rows_done.load()) / double(rows.load()) : 0.0; }, cancel, progress);
    memmap.checkAgain();
    if (straight_alpha) toStraightAlpha(image);
    py::array out = imageToArray(std::move(image), !straight_alpha);
    if (!stats) return out;
    return py::make_tuple(out, parseJson(referenceStatsJson(st)));
}

void bindReferenceFunction(py::module_& m) {
    m.def("reference", &reference, py::arg("volume"), py::arg("iso"), py::kw_only(), py::arg("spacing") = py::none(),
          py::arg("axes") = "zyx", py::arg("rays") = 4, py::arg("front_only") = false,
          py::arg("normals") = "trilinear", py::arg("analytic") = false, py::arg("view") = py::make_tuple(30.0, 20.0),
          py::arg("view_dir") = py::none(), py::arg("scale") = 1.0, py::arg("size") = py::none(),
          py::arg("frame") = py::none(), py::arg("lights") = py::none(),
          py::arg("headlight") = false, py::arg("color") = py::none(), py::arg("threads") = 0,
          py::arg("straight_alpha") = false, py::arg("progress") = py::none(), py::arg("stats") = false, R"doc(
The reference ray cast of the trilinear isosurface (isoref; docs/reference.md) on the pixel grid
and lighting render() uses for the same view options: an (H, W, 4) float32 premultiplied image,
equal to isoref --raw-out's. rays: k for k x k rays per pixel; normals "trilinear" | "central";
analytic=True with volume "builtin:sphere[:N]" or "builtin:marschner-lobb[:N]" traces the exact
surface. size, frame, straight_alpha and progress as render()'s. The GIL is released while
tracing; Ctrl-C stops it after the rows being traced.)doc");
}

}  // namespace

void bindRender(py::module_& m) {
    bindRenderFunction(m);
    bindRendererClass(m);
    bindReferenceFunction(m);
}

}  // namespace python
}  // namespace isoplane
