// SPDX-License-Identifier: BSD-3-Clause
// isoview's requests as isorender command lines (tools/isoview_session.h).
#include "tools/isoview_session.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <cstdio>
#include <mutex>

#include "render/traversal.h"
#include "tools/cli.h"
#include "tools/frame_sequence.h"
#include "tools/render_cli.h"

namespace isoplane {
namespace viewer {
namespace {

// cli::Parser keeps --quiet in a process-wide flag; requests are parsed on several threads.
std::mutex g_parse_mutex;

template <class T>
bool isFlagOf(const std::vector<cli::OptionDecl<T>>& decls, const std::string& name) {
    for (const cli::OptionDecl<T>& d : decls)
        if (*d.metavar == '\0')
            for (const std::string& n : cli::split(d.names, '|'))
                if (n == name) return true;
    return false;
}

// isorender's options that take no value, from their declarations; every other option of
// isorender takes one.
bool isFlagOption(const std::string& name) {
    return name == "--quiet" || isFlagOf(cli::tableOptionDecls(), name) || isFlagOf(cli::rendererOptionDecls(), name) ||
           isFlagOf(cli::sharedRenderOptionDecls(), name) || isFlagOf(cli::sequenceOptionDecls(), name);
}

const cli::OptionDecl<Startup>* viewerOptionNamed(const std::string& name) {
    for (const cli::OptionDecl<Startup>& d : viewerOptionDecls())
        if (name == d.names) return &d;
    return nullptr;
}

const PageKey* pageKeyOfOption(const std::string& option) {
    for (const PageKey& k : pageKeys())
        if (option == k.option) return &k;
    return nullptr;
}

bool allowedValueCharacter(char ch) {
    return (ch >= '0' && ch <= '9') || (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || ch == '.' ||
           ch == ',' || ch == ':' || ch == '+' || ch == '_' || ch == '-';
}

void checkValue(const std::string& key, const std::string& value) {
    if (value.empty()) throw BadRequest("parameter " + key + ": empty value");
    if (value.size() > kMaxValueLength)
        throw BadRequest("parameter " + key + ": value longer than " + std::to_string(kMaxValueLength) + " characters");
    if (!std::all_of(value.begin(), value.end(), allowedValueCharacter))
        throw BadRequest("parameter " + key + ": the value holds a character outside 0-9 A-Z a-z . , : + _ -");
    if (value.compare(0, 2, "--") == 0) throw BadRequest("parameter " + key + ": a value may not start with --");
}

// Splits "--name=value" into two words, so that the startup command's options are seen alike.
std::vector<std::string> words(int argc, char** argv) {
    std::vector<std::string> out;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const size_t eq = a.find('=');
        if (a.compare(0, 2, "--") == 0 && eq != std::string::npos) {
            out.push_back(a.substr(0, eq));
            out.push_back(a.substr(eq + 1));
        } else {
            out.push_back(a);
        }
    }
    return out;
}

// Takes isoview's own options out of `w`, into s.
void takeViewerOptions(std::vector<std::string>& w, Startup* s) {
    std::vector<std::string> rest;
    for (size_t i = 0; i < w.size(); ++i) {
        if (const cli::OptionDecl<Startup>* d = viewerOptionNamed(w[i])) {
            const bool flag = *d->metavar == '\0';
            if (!flag && i + 1 >= w.size())
                throw cli::UsageError("option " + w[i] + " needs a value (" + d->metavar + ")");
            try {
                d->apply(*s, w[i], flag ? "" : w[i + 1]);
            } catch (const cli::UsageError&) {
                throw;
            } catch (const Error& e) {
                throw cli::UsageError(e.what());
            }
            if (!flag) ++i;
        } else {
            if (w[i] == "--quiet") s->quiet = true;
            rest.push_back(w[i]);
        }
    }
    w = rest;
}

// Sorts the isorender words into INPUT, the page keys' values and the fixed options.
void splitWords(const std::vector<std::string>& w, Startup* s) {
    for (size_t i = 0; i < w.size(); ++i) {
        const std::string& a = w[i];
        if (a == "-o" || a == "--output" || a == "--raw-out")
            throw cli::UsageError("option " + a + ": isoview writes no files (the page's \"save PNG\" does)");
        if (a == "--turntable" || a == "--views" || a == "--rescan" || a == "--view-dir")
            throw cli::UsageError("option " + a + ": isoview turns --view's azimuth and elevation itself");
        if (a.size() < 2 || a[0] != '-') {
            if (!s->input.empty()) throw cli::UsageError("unexpected argument '" + a + "'");
            s->input = a;
            continue;
        }
        const bool flag = isFlagOption(a);
        if (!flag && i + 1 >= w.size()) {  // isorender's parser says "needs a value" or "unknown"
            s->fixed.push_back(a);
            continue;
        }
        if (const PageKey* k = pageKeyOfOption(a)) {
            // A later option wins, as in isorender: --paper sets the composite mode and normals.
            const std::string key = k->key;
            auto& in = s->initial;
            in.erase(std::remove_if(in.begin(), in.end(),
                                    [&](const auto& kv) {
                                        return (kv.first == key && k->max_count == 1) ||
                                               (key == "paper" && (kv.first == "composite" || kv.first == "normals"));
                                    }),
                     in.end());
            in.emplace_back(key, flag ? "1" : w[i + 1]);
        } else {
            s->fixed.push_back(a);
            if (!flag) s->fixed.push_back(w[i + 1]);
        }
        if (!flag) ++i;
    }
}

bool needsQuotes(const std::string& word) {
    if (word.empty()) return true;
    for (char ch : word)
        if (!(allowedValueCharacter(ch) || ch == '/' || ch == '=' || ch == '@' || ch == '%' || ch == '^'))
            return true;
    return false;
}

std::string shellWord(const std::string& word) {
    if (!needsQuotes(word)) return word;
    std::string out = "'";
    for (unsigned char ch : word) {
        if (ch == '\'') {
            out += "'\\''";
        } else if (ch < 0x20 || ch == 0x7f) {
            char buf[16];
            std::snprintf(buf, sizeof buf, "'$'\\%03o''", unsigned(ch));
            out += buf;
        } else {
            out += char(ch);
        }
    }
    return out + "'";
}

}  // namespace

const std::vector<cli::OptionDecl<Startup>>& viewerOptionDecls() {
    using Str = const std::string&;
    static const std::vector<cli::OptionDecl<Startup>> decls{
        {"--port", "N", "listen on 127.0.0.1:N (default 8765, or the next free one; 0: any)", "",
         [](Startup& s, Str o, Str v) {
             s.port = cli::parseInteger(o, v, 0, 65535);
             s.port_given = true;
         }},
        {"--no-browser", "", "print the URL only (otherwise a desktop's browser opens it)", "",
         [](Startup& s, Str, Str) { s.open_browser = false; }},
    };
    return decls;
}

const std::vector<PageKey>& pageKeys() {
    static_assert(kMaxSurfaces == size_t(kMaxSurfaceLayers), "the page offers the renderer's layers");
    static const std::vector<PageKey> keys = {
        {"iso", "--iso", false, 1},           {"surface", "--surface", false, kMaxSurfaces},
        {"view", "--view", false, 1},         {"scale", "--scale", false, 1},
        {"size", "--size", false, 1},         {"eye", "--eye", false, 1},
        {"look_at", "--look-at", false, 1},   {"fov", "--fov", false, 1},
        {"near", "--near", false, 1},         {"r", "--r", false, 1},
        {"method", "--method", false, 1},     {"quant", "--quant", false, 1},
        {"paper", "--paper", true, 1},        {"composite", "--composite", false, 1},
        {"normals", "--normals", false, 1},   {"color", "--color", false, 1},
        {"background", "--background", false, 1}, {"light", "--light", false, kMaxLights},
        {"headlight", "--headlight", true, 1}, {"clip", "--clip", false, size_t(Cutaway::kMaxPlanes)},
        {"crop", "--crop", false, 1},         {"cap", "--cap", true, 1},
    };
    return keys;
}

std::vector<std::string> pageArguments(const Query& query, const std::vector<std::string>& ignored) {
    std::vector<std::vector<std::string>> values(pageKeys().size());
    for (const auto& [key, value] : query) {
        if (std::find(ignored.begin(), ignored.end(), key) != ignored.end()) continue;
        const auto& keys = pageKeys();
        const auto it = std::find_if(keys.begin(), keys.end(), [&](const PageKey& k) { return key == k.key; });
        if (it == keys.end()) throw BadRequest("unknown parameter '" + key.substr(0, 40) + "'");
        std::vector<std::string>& slot = values[size_t(it - keys.begin())];
        if (slot.size() >= it->max_count)
            throw BadRequest(it->max_count == 1 ? "parameter " + key + " given twice"
                                                : "parameter " + key + ": more than " + std::to_string(it->max_count));
        checkValue(key, value);
        if (it->flag && value != "0" && value != "1") throw BadRequest("parameter " + key + ": give 0 or 1");
        slot.push_back(value);
    }
    std::vector<std::string> args;
    for (size_t k = 0; k < values.size(); ++k) {
        for (const std::string& v : values[k]) {
            if (pageKeys()[k].flag) {
                if (v == "1") args.push_back(pageKeys()[k].option);
            } else {
                args.push_back(pageKeys()[k].option);
                args.push_back(v);
            }
        }
    }
    return args;
}

namespace {

std::string percentDecode(const std::string& text) {
    std::string out;
    for (size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '+') {
            out += ' ';
        } else if (text[i] != '%') {
            out += text[i];
        } else {
            const auto hex = [&](size_t k) {
                const char c = k < text.size() ? text[k] : '\0';
                const char* digits = "0123456789abcdef";
                const char* at = c ? std::strchr(digits, std::tolower(static_cast<unsigned char>(c))) : nullptr;
                if (!at) throw BadRequest("a malformed percent escape in the request");
                return int(at - digits);
            };
            out += char(16 * hex(i + 1) + hex(i + 2));
            i += 2;
        }
    }
    return out;
}

}  // namespace

Query parseQuery(const std::string& target, size_t max_params) {
    Query out;
    const size_t start = target.find('?');
    if (start == std::string::npos) return out;
    const std::string text = target.substr(start + 1, target.find('#', start) - start - 1);
    for (size_t at = 0; at <= text.size();) {
        const size_t end = std::min(text.find('&', at), text.size());
        const std::string pair = text.substr(at, end - at);
        if (!pair.empty()) {
            if (out.size() >= max_params) throw BadRequest("too many parameters");
            const size_t eq = pair.find('=');
            out.emplace_back(percentDecode(pair.substr(0, eq)), eq == std::string::npos ? "" : percentDecode(pair.substr(eq + 1)));
        }
        at = end + 1;
    }
    return out;
}

RenderCommand parseRenderCommand(const std::string& input, const std::vector<std::string>& args) {
    RenderCommand c;
    c.args = args;
    std::string parsed_input;
    cli::SharedRenderOptions shared;
    cli::SequenceOptions sequence;
    std::vector<std::string> argv_words = {"isorender", input};
    argv_words.insert(argv_words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : argv_words) argv.push_back(w.data());
    std::vector<cli::Frame> frames;
    try {
        std::lock_guard<std::mutex> lock(g_parse_mutex);
        cli::Parser p("isorender", "isorender INPUT [options] -o OUT.png");
        p.positional("INPUT", &parsed_input);
        cli::addTableOptions(p, c.table);
        cli::addRenderOptions(p, c.opt);
        cli::addSharedRenderOptions(p, shared);
        cli::addSequenceOptions(p, sequence);
        if (!p.parse(int(argv.size()), argv.data())) throw BadRequest("--help and --version are not requests");
        if (sequence.isSequence()) throw BadRequest("one image per request: no list or sweep of isovalues, no views");
        if (!shared.output.empty() || !shared.raw_out.empty()) throw BadRequest("no output files in a request");
        cli::finishScene(shared);
        frames = cli::expandFrames(sequence, shared.view);
    } catch (const BadRequest&) {
        throw;
    } catch (const Error& e) {
        throw BadRequest(e.what());
    }
    if (parsed_input != input) throw BadRequest("an argument is not an option: '" + parsed_input + "'");
    c.opt.view = frames.at(0).view;
    c.opt.iso = frames.at(0).iso;
    c.opt.lighting = shared.lighting(c.opt.lighting);
    c.opt.surfaces = shared.layers(c.opt.lighting);
    c.opt.cut = shared.cut;
    c.opt.threads = shared.threads;
    c.bits = shared.bits;
    c.load = shared.load;
    c.have_background = shared.have_background;
    std::copy(shared.background, shared.background + 3, c.background);
    return c;
}

bool parseStartup(int argc, char** argv, Startup* s) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help" || a == "--version") {
            cli::Parser p("isoview", "isoview INPUT [isorender's options] [--port N] [--no-browser]",
                          "Serves a page on 127.0.0.1 that turns INPUT's isosurface and slides its isovalue;\n"
                          "every image is isorender's for the command line the page shows.");
            std::string ignored;
            p.positional("INPUT", &ignored);
            cli::TableChoice table;
            RenderOptions opt;
            cli::addTableOptions(p, table);
            cli::SharedRenderOptions shared;
            cli::addRenderOptions(p, opt);
            cli::addSharedRenderOptions(p, shared);
            Startup viewer;
            cli::declare(p, viewerOptionDecls(), viewer);
            p.value("--iso", "L", "the first isovalue", [](const std::string&, const std::string&) {});
            p.epilog("Exit status: 0 stopped by Ctrl-C or SIGTERM, 1 failure (input, table, port), 2 bad command line.");
            char* one[] = {argv[0], argv[i]};
            return p.parse(2, one);
        }
    }
    std::vector<std::string> w = words(argc, argv);
    takeViewerOptions(w, s);
    splitWords(w, s);
    if (s->input.empty()) throw cli::UsageError("no INPUT given");
    try {
        std::vector<std::string> all = s->fixed;
        const std::vector<std::string> page = pageArguments(s->initial, {});
        all.insert(all.end(), page.begin(), page.end());
        parseRenderCommand(s->input, all);
    } catch (const BadRequest& e) {
        throw cli::UsageError(e.what());
    }
    return true;
}

std::string shellCommand(const std::string& input, const std::vector<std::string>& args, const std::string& output) {
    std::string out = "isorender " + shellWord(input);
    for (const std::string& a : args) out += " " + shellWord(a);
    return out + " -o " + shellWord(output);
}

}  // namespace viewer
}  // namespace isoplane
