// SPDX-License-Identifier: BSD-3-Clause
// isoplane.render and isoplane.reference: isorender's renderer (render/renderer.h) and isoref's
// reference ray caster (render/reference/reference.h) on a numpy array or a volume file, with the
// same defaults as the tools, so that the same settings give the same float image bit for bit.
#include "python/bindings.h"
#include "python/keyword_args.h"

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
#include <stdexcept>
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
#include "tools/render_args.h"
#include "tools/reference_args.h"
#include "tools/render_cli.h"
#include "tablegen/standard_tables.h"

namespace isoplane {
namespace python {
namespace {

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
        const auto& decls = cli::tableOptionDecls();
        cli::TableChoice choice;
        if (!r_arg.is_none()) applyKeyword(decls, choice, "r", std::to_string(r_arg.cast<int>()));
        applyKeyword(decls, choice, "method", method_name);
        if (!level_arg.is_none()) applyKeyword(decls, choice, "level", numberText(level_arg.cast<double>()));
        const int r = choice.r;
        const Method method = choice.method;
        const double level = choice.tableLevel();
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
    std::shared_ptr<ImageBuffers> images = std::make_shared<ImageBuffers>();
    explicit PyRenderer(PyVolume v) : volume(std::move(v)), renderer(std::make_unique<Renderer>(volume.volume)) {}
};

// RenderOptions from render()'s keywords, checked by the options declared for them, in the order
// isorender checks its options.
RenderOptions renderOptions(py::object iso, bool paper, py::object composite, py::object normals,
                            const std::string& quant, py::object refine, double clamp_step, py::object window,
                            bool skip, bool occlusion) {
    const auto& decls = cli::rendererOptionDecls();
    RenderOptions opt;
    opt.iso = iso.is_none() ? NAN : iso.cast<double>();
    if (!iso.is_none() && !std::isfinite(opt.iso)) throw py::value_error("iso must be a finite number (None: the midpoint of the data range)");
    applyKeyword(decls, opt, "quant", quant);
    applyFlagKeyword(decls, opt, "paper", paper);
    if (!composite.is_none()) {
        applyKeyword(decls, opt, "composite", composite.cast<std::string>());
        if (paper && opt.composite != CompositeMode::Add) throw py::value_error("paper=True composites with 'add'");
    }
    if (!normals.is_none()) {
        applyKeyword(decls, opt, "normals", normals.cast<std::string>());
        if (paper && opt.normals != NormalSource::Table) throw py::value_error("paper=True shades with the table's normals");
    }
    if (!refine.is_none()) applyKeyword(decls, opt, "refine", numberText(refine.cast<double>()));
    applyKeyword(decls, opt, "clamp_step", numberText(clamp_step));
    if (!window.is_none()) applyKeyword(decls, opt, "window", numbersText(window, "window"));
    applyFlagKeyword(decls, opt, "skip", skip);
    applyFlagKeyword(decls, opt, "occlusion", occlusion);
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
                  py::object size, py::object frame, py::object lights, bool headlight, py::object color,
                  py::object surfaces, py::object clip, py::object crop, bool cap, py::object eye, py::object look_at,
                  py::object fov, py::object near, int threads, bool skip, bool occlusion, bool keep_cells,
                  bool straight_alpha, py::object progress, bool stats) {
    PyRenderer* kept = py::isinstance<PyRenderer>(volume_obj) ? &volume_obj.cast<PyRenderer&>() : nullptr;
    if (kept && (!spacing.is_none() || axes != "zyx"))
        throw py::value_error("an isoplane.Renderer keeps the spacing and axes it was made with");
    const PyVolume pv = kept ? kept->volume : toVolume(volume_obj, spacing, axes);
    RenderOptions opt = renderOptions(iso, paper, composite, normals, quant, refine, clamp_step, window, skip, occlusion);
    const Scene scene = sceneArgs(view, view_dir, scale, size, frame, lights, headlight, color,
                                  {surfaces, clip, crop, cap, eye, look_at, fov, near});
    opt.view = scene.view;
    opt.lighting = scene.lighting;
    opt.surfaces = scene.surfaces;
    opt.cut = scene.cut;
    opt.threads = threadsArg(threads);
    checkProgress(progress);
    opt.keep_surface_cells = keep_cells && kept;  // a one-off renderer has no next image
    TableChoice chosen = chooseTable(table, r, method, level, tables, opt.threads, kept ? &kept->table : nullptr);
    opt.table_name = chosen.name;
    Image image = kept ? kept->images->take() : Image();
    RenderStats st;
    const MemmapCheck memmap(pv);
    renderWatched(kept, pv, *chosen.table, opt, image, &st, progress);
    memmap.checkAgain();
    if (st.surface_cells == 0) warnOfEmptyImage(pv, st);
    const TableAnswerVerdict verdict = judgeTableAnswers(st, chosen.name, pv.volume.source);
    if (!verdict.failure.empty()) throw Error(verdict.failure);
    if (!verdict.warning.empty()) py::module_::import("warnings").attr("warn")(verdict.warning);
    if (straight_alpha) toStraightAlpha(image);
    py::array out = imageToArray(std::move(image), !straight_alpha, kept ? kept->images : nullptr);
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
surfaces=[iso or (iso, opacity[, (r, g, b)]), ...]  translucent layers instead of iso
         (isorender --surface); clip=[(nx, ny, nz, d), ...], crop=((x0, x1), (y0, y1), (z0, z1)),
         cap: cut-aways (--clip, --crop, --cap); eye=(x, y, z), look_at=(x, y, z), fov, near: a
         perspective camera (--eye, --look-at, --fov, --near)
size=(W, H)  the image's size in pixels, the volume fitted into it (isorender --size WxH;
         instead of scale)
frame    "box" (default: the volume's box fills the image) or "sphere" (its bounding sphere
         does: every view the same size, for turntables; isorender --frame)
threads  0: every core; skip, occlusion: empty-space skipping and occlusion culling
keep_cells  with an isoplane.Renderer: keep this isovalue's surface cells for its next images
         (several views of one isovalue; the first collects them, the later ones read them
         instead of the volume; the same images; docs/design/renderer.md "Sequences")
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
          py::arg("headlight") = false, py::arg("color") = py::none(), py::arg("surfaces") = py::none(),
          py::arg("clip") = py::none(), py::arg("crop") = py::none(), py::arg("cap") = false,
          py::arg("eye") = py::none(), py::arg("look_at") = py::none(), py::arg("fov") = py::none(),
          py::arg("near") = py::none(), py::arg("threads") = 0, py::arg("skip") = true, py::arg("occlusion") = true, py::arg("keep_cells") = false,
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

py::object reference(py::object volume_obj, py::object iso_obj, py::object spacing, const std::string& axes, int rays,
                     bool front_only, const std::string& normals, bool analytic, py::object view, py::object view_dir,
                     double scale, py::object size, py::object frame, py::object lights, bool headlight,
                     py::object color, py::object surfaces, py::object clip, py::object crop, bool cap, py::object eye,
                     py::object look_at, py::object fov, py::object near, int threads, bool straight_alpha,
                     py::object progress, bool stats) {
    // iso or surfaces, as render(): a layered scene gives its levels in surfaces=.
    if (!iso_obj.is_none() && !surfaces.is_none()) throw py::value_error("iso and surfaces exclude each other: give iso as a surface");
    if (iso_obj.is_none() && surfaces.is_none()) throw py::value_error("reference() needs iso or surfaces");
    const double iso = iso_obj.is_none() ? NAN : iso_obj.cast<double>();
    if (!iso_obj.is_none() && !std::isfinite(iso)) throw py::value_error("iso must be a finite number");
    const auto& decls = cli::referenceOptionDecls();
    cli::ReferenceChoice own;
    applyKeyword(decls, own, "rays", std::to_string(rays));
    applyFlagKeyword(decls, own, "front_only", front_only);
    applyKeyword(decls, own, "normals", normals);
    applyFlagKeyword(decls, own, "analytic", analytic);
    ReferenceOptions opt = own.opt;
    opt.iso = iso;
    if (own.analytic) {
        const std::string spec = py::isinstance<py::str>(volume_obj) ? volume_obj.cast<std::string>() : "";
        if (spec.rfind("builtin:sphere", 0) == 0)
            opt.surface = ReferenceSurface::AnalyticSphere;
        else if (spec.rfind("builtin:marschner-lobb", 0) == 0)
            opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
        else
            throw py::value_error("analytic=True needs volume 'builtin:sphere[:N]' or 'builtin:marschner-lobb[:N]'");
    }
    const Scene scene = sceneArgs(view, view_dir, scale, size, frame, lights, headlight, color,
                                  {surfaces, clip, crop, cap, eye, look_at, fov, near});
    opt.view = scene.view;
    opt.lighting = scene.lighting;
    opt.surfaces = scene.surfaces;
    opt.cut = scene.cut;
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
    m.def("reference", &reference, py::arg("volume"), py::arg("iso") = py::none(), py::kw_only(), py::arg("spacing") = py::none(),
          py::arg("axes") = "zyx", py::arg("rays") = 4, py::arg("front_only") = false,
          py::arg("normals") = "trilinear", py::arg("analytic") = false, py::arg("view") = py::make_tuple(30.0, 20.0),
          py::arg("view_dir") = py::none(), py::arg("scale") = 1.0, py::arg("size") = py::none(),
          py::arg("frame") = py::none(), py::arg("lights") = py::none(),
          py::arg("headlight") = false, py::arg("color") = py::none(), py::arg("surfaces") = py::none(),
          py::arg("clip") = py::none(), py::arg("crop") = py::none(), py::arg("cap") = false,
          py::arg("eye") = py::none(), py::arg("look_at") = py::none(), py::arg("fov") = py::none(),
          py::arg("near") = py::none(), py::arg("threads") = 0, py::arg("straight_alpha") = false, py::arg("progress") = py::none(), py::arg("stats") = false, R"doc(
The reference ray cast of the trilinear isosurface (isoref; docs/design/reference.md) on the pixel grid
and lighting render() uses for the same view options: an (H, W, 4) float32 premultiplied image,
equal to isoref --raw-out's. rays: k for k x k rays per pixel; normals "trilinear" | "central";
analytic=True with volume "builtin:sphere[:N]" or "builtin:marschner-lobb[:N]" traces the exact
surface. iso=None with surfaces=: every crossing of every layer composited front to back. size, frame, surfaces, clip, crop, cap, eye, look_at, fov, near, straight_alpha and
progress as render()'s. The GIL is released while
tracing; Ctrl-C stops it after the rows being traced.)doc");
}

// The keywords of render() (or of reference()) that stand for a declared option of the tools, in
// the declarations' order.
std::vector<std::string> declaredKeywords(const std::string& function) {
    std::vector<std::string> out;
    auto add = [&out](const auto& decls) {
        for (const auto& d : decls)
            if (*d.keyword) out.push_back(d.keyword);
    };
    if (function == "render") {
        add(cli::tableOptionDecls());
        add(cli::rendererOptionDecls());
    } else if (function == "reference") {
        add(cli::referenceOptionDecls());
    } else {
        throw py::value_error("function must be 'render' or 'reference', not '" + function + "'");
    }
    add(cli::sharedRenderOptionDecls());
    return out;
}

}  // namespace

void bindRender(py::module_& m) {
    m.def("_declared_keywords", &declaredKeywords, py::arg("function") = "render",
          "The keywords of render() or reference() that stand for an option of the tools (isorender's and\n"
          "isoref's declarations), which check their values with the tools' own code.");
    bindRenderFunction(m);
    bindRendererClass(m);
    bindReferenceFunction(m);
}

}  // namespace python
}  // namespace isoplane
