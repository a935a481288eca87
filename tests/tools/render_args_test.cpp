// SPDX-License-Identifier: BSD-3-Clause
// The render options declared once (tools/render_args.h, render_cli.h, reference_args.h):
// every declaration on every renderer's --help, parsed by the shared parser into its field,
// refused with the same message however it is reached.
#include "tools/render_args.h"

#include <catch2/catch.hpp>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/run_checked.h"
#include "tools/frame_sequence.h"
#include "tools/isoview_session.h"
#include "tools/reference_args.h"
#include "tools/render_cli.h"

using namespace isoplane;

namespace {

std::vector<std::string> spellings(const char* names) { return cli::split(names, '|'); }

template <class T>
void collectNames(const std::vector<cli::OptionDecl<T>>& decls, std::vector<std::string>& out) {
    for (const auto& d : decls)
        for (const std::string& n : spellings(d.names)) out.push_back(n);
}

std::vector<std::string> sharedNames() {
    std::vector<std::string> out;
    collectNames(cli::sharedRenderOptionDecls(), out);
    return out;
}

std::vector<std::string> allNames() {
    std::vector<std::string> out;
    collectNames(cli::tableOptionDecls(), out);
    collectNames(cli::rendererOptionDecls(), out);
    collectNames(cli::sharedRenderOptionDecls(), out);
    return out;
}

// The program's --help, each option name as the first word of a row or in an "(also ...)".
void checkHelpLists(const std::string& command, const std::vector<std::string>& names) {
    const isoplane_test::CommandResult r = isoplane_test::runChecked(command + " --help");
    REQUIRE(r.status == 0);
    for (const std::string& n : names) {
        INFO(command << " " << n);
        const bool row = r.output.find("\n  " + n + " ") != std::string::npos ||
                         r.output.find("\n  " + n + "\n") != std::string::npos;
        CHECK((row || r.output.find("also " + n) != std::string::npos));
    }
}

}  // namespace

TEST_CASE("options: every declared option is on the --help of every renderer") {
    const std::vector<std::string> all = allNames();
    REQUIRE(all.size() >= 35);
    std::vector<std::string> isorender = all;
    collectNames(cli::sequenceOptionDecls(), isorender);
    checkHelpLists(ISORENDER_EXE, isorender);
#ifdef ISOVIEW_EXE
    std::vector<std::string> isoview = all;
    collectNames(viewer::viewerOptionDecls(), isoview);
    isoview.push_back("--iso");
    checkHelpLists(ISOVIEW_EXE, isoview);
#endif
    std::vector<std::string> isoref = sharedNames();
    collectNames(cli::referenceOptionDecls(), isoref);
    checkHelpLists(ISOREF_EXE, isoref);
#ifdef ISORENDER_MPI_EXE
    checkHelpLists("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 60 " ISORENDER_MPI_EXE, all);
#endif
}

TEST_CASE("options: names and Python keywords are declared once each") {
    std::set<std::string> names, keywords;
    for (const std::string& n : allNames()) CHECK(names.insert(n).second);
    auto take = [&keywords](const auto& decls) {
        for (const auto& d : decls) {
            CHECK(!d.help.empty());
            if (*d.keyword) CHECK(keywords.insert(d.keyword).second);
        }
    };
    take(cli::tableOptionDecls());
    take(cli::rendererOptionDecls());
    take(cli::sharedRenderOptionDecls());
    for (const char* k : {"r", "method", "composite", "normals", "refine", "window", "skip", "view", "size", "lights",
                          "threads", "color"})
        CHECK(keywords.count(k) == 1);
}

TEST_CASE("options: the parser stores each declared option in its field") {
    cli::TableChoice table;
    RenderOptions opt;
    cli::SharedRenderOptions shared;
    cli::Parser p("t", "t [options]");
    cli::addTableOptions(p, table);
    cli::addRenderOptions(p, opt);
    cli::addSharedRenderOptions(p, shared);
    std::vector<std::string> words = {"t", "--r", "5", "--method=vector-area", "--composite", "add", "--normals",
                                      "gradient", "--refine", "0.25", "--window", "1,9", "--no-skip", "--view",
                                      "-40,15", "--size", "64x48", "--frame", "sphere", "--light", "0,0,2,1,0,0",
                                      "--headlight", "--threads", "256", "--raw-header", "12", "-o", "x.png",
                                      "--stats"};
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(&w[0]);
    REQUIRE(p.parse(int(argv.size()), argv.data()));
    CHECK(table.r == 5);
    CHECK(table.have_r);
    CHECK(table.method == Method::VectorArea);
    CHECK(opt.composite == CompositeMode::Add);
    CHECK(opt.normals == NormalSource::Gradient);
    CHECK(opt.refine == 0.25);
    CHECK(opt.window_lo == 1);
    CHECK(opt.window_hi == 9);
    CHECK(!opt.skip);
    CHECK(opt.occlusion);
    CHECK(shared.view.azimuth_deg == -40);
    CHECK(shared.view.elevation_deg == 15);
    CHECK(shared.view.width == 64);
    CHECK(shared.view.height == 48);
    CHECK(shared.view.framing == ViewSpec::Framing::Sphere);
    REQUIRE(shared.lights.size() == 1);
    CHECK(shared.lights[0].to_light[2] == 1.0);
    CHECK(shared.lights[0].color[0] == 1.0);
    CHECK(shared.lighting(Lighting()).lights.size() == 2);  // --headlight adds the eye's light back
    CHECK(shared.threads == 256);
    CHECK(shared.load.raw.header_bytes == 12);
    CHECK(shared.output == "x.png");
    CHECK(shared.stats);
    const std::string help = p.help();
    for (const std::string& n : allNames()) CHECK(help.find(n) != std::string::npos);
}

TEST_CASE("options: a bad value gives one message, by spelling or by keyword") {
    const auto& decls = cli::sharedRenderOptionDecls();
    const cli::OptionDecl<cli::SharedRenderOptions>* threads = cli::findKeyword(decls, "threads");
    REQUIRE(threads);
    cli::SharedRenderOptions s;
    CHECK_THROWS_WITH(threads->apply(s, "threads", "257"), "option threads: 257 is outside 1.." +
                                                               std::to_string(cli::kMaxRenderThreads));
    const isoplane_test::CommandResult r =
        isoplane_test::runChecked(std::string(ISORENDER_EXE) + " builtin:sphere:8 -o never.png --threads 257 2>&1");
    CHECK(r.status == cli::kExitUsage);
    CHECK_THAT(r.output, Catch::Contains("option --threads: 257 is outside 1..256"));
    const isoplane_test::CommandResult ref =
        isoplane_test::runChecked(std::string(ISOREF_EXE) + " builtin:sphere:8 --iso 1 -o never.png --threads 257 2>&1");
    CHECK_THAT(ref.output, Catch::Contains("option --threads: 257 is outside 1..256"));
    CHECK(cli::findKeyword(decls, "no-such-keyword") == nullptr);
}

namespace {

// The message `decl` gives for the first of a few bad values it refuses ("" when it takes them
// all: a file name), and that value.
template <class T>
std::pair<std::string, std::string> declaredRefusal(const cli::OptionDecl<T>& decl) {
    const std::string option = spellings(decl.names)[0];
    for (const char* bad : {"bogus", "nan", "0", "-1", "1e400"}) {
        T target{};
        try {
            decl.apply(target, option, bad);
        } catch (const Error& e) {
            return {bad, e.what()};
        }
    }
    return {"", ""};
}

// Runs `command OPTION BAD` for every declaration with a value that refuses some value, and
// checks that the program exits 2 with the declaration's own message. Returns how many it ran.
template <class T>
int checkRefusals(const std::string& command, const std::vector<cli::OptionDecl<T>>& decls,
                  const std::set<std::string>& skipped = {}) {
    int checked = 0;
    for (const cli::OptionDecl<T>& d : decls) {
        const std::string option = spellings(d.names)[0];
        if (!*d.metavar || skipped.count(option)) continue;
        const auto [bad, message] = declaredRefusal(d);
        if (message.empty()) continue;
        const isoplane_test::CommandResult r = isoplane_test::runChecked(command + " " + option + " " + bad + " 2>&1");
        INFO(command << " " << option << " " << bad << ": " << r.output);
        CHECK(r.status == cli::kExitUsage);
        CHECK_THAT(r.output, Catch::Contains(message));
        ++checked;
    }
    return checked;
}

}  // namespace

TEST_CASE("options: a bad value of every declared option gives the declared message on every renderer") {
    const std::string isorender = std::string(ISORENDER_EXE) + " builtin:sphere:8 -o never.png";
    int checked = checkRefusals(isorender, cli::tableOptionDecls()) + checkRefusals(isorender, cli::rendererOptionDecls()) +
                  checkRefusals(isorender, cli::sharedRenderOptionDecls()) +
                  checkRefusals(isorender, cli::sequenceOptionDecls());
    CHECK(checked >= 20);
    const std::string isoref = std::string(ISOREF_EXE) + " builtin:sphere:8 --iso 1 -o never.png";
    checked = checkRefusals(isoref, cli::sharedRenderOptionDecls()) + checkRefusals(isoref, cli::referenceOptionDecls());
    CHECK(checked >= 15);
#ifdef ISOVIEW_EXE
    // isoview refuses the options of files and sequences whatever their value; --port is its own.
    const std::string isoview = "timeout 30 " + std::string(ISOVIEW_EXE) + " builtin:sphere:8 --no-browser";
    const std::set<std::string> refused_whole = {"--view-dir", "--turntable", "--views"};
    checked = checkRefusals(isoview, viewer::viewerOptionDecls()) + checkRefusals(isoview, cli::tableOptionDecls()) +
              checkRefusals(isoview, cli::rendererOptionDecls()) +
              checkRefusals(isoview, cli::sharedRenderOptionDecls(), refused_whole) +
              checkRefusals(isoview, cli::sequenceOptionDecls(), refused_whole);
    CHECK(checked >= 20);
#endif
}

TEST_CASE("options: the sequence options are parsed by their declarations") {
    cli::SequenceOptions seq;
    cli::Parser p("t", "t [options]");
    cli::addSequenceOptions(p, seq);
    std::vector<std::string> words = {"t", "--iso=1:3:1", "--turntable", "4", "--views", "v.txt", "--rescan"};
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(&w[0]);
    REQUIRE(p.parse(int(argv.size()), argv.data()));
    CHECK(seq.isovalues == std::vector<double>{1, 2, 3});
    CHECK(seq.iso_list);
    CHECK(seq.turntable == 4);
    CHECK(seq.views_file == "v.txt");
    CHECK(seq.rescan);
    const cli::OptionDecl<cli::SequenceOptions>& turntable = cli::sequenceOptionDecls()[1];
    REQUIRE(std::string(turntable.names) == "--turntable");
    CHECK_THROWS_WITH(turntable.apply(seq, "--turntable", "0"), "option --turntable: the frame count must be 1..100000");
    cli::SequenceOptions one;
    cli::sequenceOptionDecls()[0].apply(one, "--iso", "7");
    CHECK(one.isovalues == std::vector<double>{7});
    CHECK_FALSE(one.iso_list);
    viewer::Startup s;
    for (const auto& d : viewer::viewerOptionDecls())
        if (std::string(d.names) == "--port") {
            CHECK_THROWS_WITH(d.apply(s, "--port", "70000"), "option --port: 70000 is outside 0..65535");
            d.apply(s, "--port", "0");
        }
    CHECK(s.port == 0);
    CHECK(s.port_given);
}

namespace {

// The shared options of `words` (each an option or its value), parsed, with finishScene applied.
cli::SharedRenderOptions parsedScene(std::vector<std::string> words) {
    cli::SharedRenderOptions s;
    cli::Parser p("isorender", "isorender INPUT");
    std::string input;
    p.positional("INPUT", &input);
    cli::addSharedRenderOptions(p, s);
    words.insert(words.begin(), {"isorender", "in.nhdr"});
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    if (!p.parse(int(argv.size()), argv.data())) throw std::logic_error("--help answered");
    cli::finishScene(s);
    return s;
}

std::string sceneError(const std::vector<std::string>& words) {
    try {
        parsedScene(words);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("options: layers, cut-aways and the perspective camera parse into the scene") {
    const cli::SharedRenderOptions s =
        parsedScene({"--color", "0.1,0.2,0.3", "--surface", "40", "--surface", "90,0.3", "--surface", "120,0.5,1,0,0.5",
                     "--clip", "1,0,0,30", "--crop", "0:10,2.5:20,3:4", "--cap", "--eye", "1,2,3", "--look-at", "4,5,6",
                     "--fov", "30", "--near", "0.5"});
    Lighting base;
    const std::vector<SurfaceLayer> layers = s.layers(s.lighting(base));
    REQUIRE(layers.size() == 3);
    CHECK(layers[0].iso == 40);
    CHECK(layers[0].opacity == 1);
    CHECK(layers[0].color == std::array<double, 3>{0.1, 0.2, 0.3});  // the --color
    CHECK(layers[1].opacity == 0.3);
    CHECK(layers[2].color == std::array<double, 3>{1, 0, 0.5});
    REQUIRE(s.cut.planes.size() == 1);
    CHECK(s.cut.planes[0] == std::array<double, 4>{1, 0, 0, 30});
    CHECK(s.cut.has_crop);
    CHECK(s.cut.crop[1][0] == 2.5);
    CHECK(s.cut.crop[2][1] == 4);
    CHECK(s.cut.cap);
    CHECK(s.view.perspective);
    CHECK(s.view.eye == std::array<double, 3>{1, 2, 3});
    CHECK(s.view.look_at == std::array<double, 3>{4, 5, 6});
    CHECK(s.view.fov_deg == 30);
    CHECK(s.view.near == 0.5);
    CHECK((s.view.width == 512 && s.view.height == 512));
    CHECK(parsedScene({"--eye", "1,2,3", "--look-at", "0,0,0", "--size", "64x32"}).view.width == 64);
    CHECK(parsedScene({}).cut.empty());
}

TEST_CASE("options: bad layers, cut-aways and perspective cameras are refused, naming the option") {
    CHECK(sceneError({"--surface", "1,0"}).find("--surface: the opacity must lie in (0, 1]") != std::string::npos);
    CHECK(sceneError({"--surface", "1,1.5"}).find("opacity") != std::string::npos);
    CHECK(sceneError({"--surface", "1,1,0.5"}).find("give ISO, ISO,OPACITY or ISO,OPACITY,R,G,B") != std::string::npos);
    CHECK(sceneError({"--surface", "1,1,0.5,2,0"}).find("0..1") != std::string::npos);
    CHECK(sceneError({"--clip", "0,0,0,1"}).find("--clip: the normal must not be zero") != std::string::npos);
    std::vector<std::string> seven;
    for (int i = 0; i < 7; ++i) seven.insert(seven.end(), {"--clip", "1,0,0,1"});
    CHECK(sceneError(seven).find("at most 6 clip planes") != std::string::npos);
    CHECK(sceneError({"--crop", "0:1,0:1"}).find("--crop: expected X0:X1,Y0:Y1,Z0:Z1") != std::string::npos);
    CHECK(sceneError({"--crop", "0:1,5:2,0:1"}).find("0 <= LO < HI") != std::string::npos);
    CHECK(sceneError({"--crop", "-1:1,0:2,0:1"}).find("0 <= LO < HI") != std::string::npos);
    CHECK(sceneError({"--eye", "1,2,3"}) == "--eye needs --look-at");
    CHECK(sceneError({"--look-at", "1,2,3"}) == "--look-at needs --eye");
    CHECK(sceneError({"--fov", "30"}).find("need a perspective camera") != std::string::npos);
    CHECK(sceneError({"--eye", "1,2,3", "--look-at", "1,2,3"}) == "--eye and --look-at must differ");
    CHECK(sceneError({"--eye", "1,2,3", "--look-at", "0,0,0", "--fov", "170"}).find("(0, 170)") != std::string::npos);
    CHECK(sceneError({"--eye", "1,2,3", "--look-at", "0,0,0", "--near", "0"}).find("greater than 0") != std::string::npos);
    CHECK(sceneError({"--eye", "1,2,3", "--look-at", "0,0,0", "--scale", "2"}).find("--scale does not apply") !=
          std::string::npos);
    CHECK(sceneError({"--eye", "1,2,3", "--look-at", "0,0,0", "--frame", "sphere"}).find("--frame does not apply") !=
          std::string::npos);
}
