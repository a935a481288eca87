// SPDX-License-Identifier: BSD-3-Clause
// The shared command-line parser, number checks, exit statuses and progress line (tools/cli.h).
#include "tools/cli.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace isoplane {
namespace cli {
namespace {

std::atomic<bool> g_quiet{false};

std::vector<std::string> splitNames(const std::string& names) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t bar; (bar = names.find('|', start)) != std::string::npos; start = bar + 1)
        out.push_back(names.substr(start, bar - start));
    out.push_back(names.substr(start));
    return out;
}

std::string formatNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    return buf;
}

// strtod over the whole text; UsageError unless it is a finite number.
double finiteNumber(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0') throw UsageError("option " + option + ": '" + text + "' is not a number");
    if (!std::isfinite(v)) throw UsageError("option " + option + ": '" + text + "' is not a finite number");
    return v;
}

[[noreturn]] void outside(const std::string& option, const std::string& text, const std::string& lo,
                          const std::string& hi) {
    throw UsageError("option " + option + ": " + text + " is outside " + lo + ".." + hi);
}

}  // namespace

bool quiet() { return g_quiet; }

int parseInteger(const std::string& option, const std::string& text, int lo, int hi) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0') {
        finiteNumber(option, text);  // says "not a number" or "not finite" where that is the fault
        throw UsageError("option " + option + ": '" + text + "' is not an integer");
    }
    if (v < 0 && lo >= 0) throw UsageError("option " + option + ": " + text + " is negative");
    if (errno == ERANGE || v < lo || v > hi) outside(option, text, std::to_string(lo), std::to_string(hi));
    return int(v);
}

uint64_t parseCount(const std::string& option, const std::string& text, uint64_t lo, uint64_t hi) {
    const double v = finiteNumber(option, text);
    if (v < 0) throw UsageError("option " + option + ": " + text + " is negative");
    if (v != std::floor(v)) throw UsageError("option " + option + ": " + text + " is not a whole number");
    if (v < double(lo) || v > double(hi)) outside(option, text, formatNumber(double(lo)), formatNumber(double(hi)));
    return uint64_t(v);
}

double parseBoundedNumber(const std::string& option, const std::string& text, double lo, double hi) {
    const double v = finiteNumber(option, text);
    if (v < lo || v > hi) {
        if (v < 0 && lo >= 0) throw UsageError("option " + option + ": " + text + " is negative");
        outside(option, text, formatNumber(lo), formatNumber(hi));
    }
    return v;
}

double parsePositiveNumber(const std::string& option, const std::string& text) {
    const double v = finiteNumber(option, text);
    if (v < 0) throw UsageError("option " + option + ": " + text + " is negative");
    if (v == 0) throw UsageError("option " + option + ": " + text + " is not above 0");
    return v;
}

std::string supportedRanges() { return std::to_string(kMinRange) + ".." + std::to_string(kMaxRange); }

int checkRange(const std::string& option, int r) {
    if (r < kMinRange || r > kMaxRange)
        throw UsageError("option " + option + ": r = " + std::to_string(r) + " is outside " + supportedRanges());
    return r;
}

Parser::Parser(std::string tool, std::string synopsis, std::string description)
    : tool_(std::move(tool)), synopsis_(std::move(synopsis)), description_(std::move(description)) {
    g_quiet = false;
}

Parser& Parser::flag(const std::string& names, const std::string& help, bool* target) {
    return action(names, help, [target] { *target = true; });
}

Parser& Parser::action(const std::string& names, const std::string& help, std::function<void()> on_given) {
    options_.push_back({splitNames(names), "", help, [on_given](const std::string&, const std::string&) { on_given(); }});
    return *this;
}

Parser& Parser::value(const std::string& names, const std::string& metavar, const std::string& help,
                      std::function<void(const std::string&, const std::string&)> handler) {
    options_.push_back({splitNames(names), metavar, help, std::move(handler)});
    return *this;
}

Parser& Parser::text(const std::string& names, const std::string& metavar, const std::string& help,
                     std::string* target) {
    return value(names, metavar, help, [target](const std::string&, const std::string& v) { *target = v; });
}

Parser& Parser::integer(const std::string& names, const std::string& metavar, const std::string& help, int* target,
                        int lo, int hi) {
    return value(names, metavar, help,
                 [=](const std::string& o, const std::string& v) { *target = parseInteger(o, v, lo, hi); });
}

Parser& Parser::count(const std::string& names, const std::string& metavar, const std::string& help,
                      uint64_t* target, uint64_t lo, uint64_t hi) {
    return value(names, metavar, help,
                 [=](const std::string& o, const std::string& v) { *target = parseCount(o, v, lo, hi); });
}

Parser& Parser::number(const std::string& names, const std::string& metavar, const std::string& help,
                       double* target, double lo, double hi) {
    return value(names, metavar, help,
                 [=](const std::string& o, const std::string& v) { *target = parseBoundedNumber(o, v, lo, hi); });
}

Parser& Parser::positive(const std::string& names, const std::string& metavar, const std::string& help,
                         double* target) {
    return value(names, metavar, help,
                 [=](const std::string& o, const std::string& v) { *target = parsePositiveNumber(o, v); });
}

Parser& Parser::rest(std::vector<std::string>* target) {
    rest_ = target;
    return *this;
}

Parser& Parser::positional(const std::string& metavar, std::string* target, bool required) {
    positionals_.push_back({metavar, target, required});
    return *this;
}

Parser& Parser::epilog(const std::string& text) {
    epilog_ = text;
    return *this;
}

const Parser::Option* Parser::find(const std::string& name) const {
    for (const Option& o : options_)
        for (const std::string& n : o.names)
            if (n == name) return &o;
    return nullptr;
}

void Parser::take(const Option& o, const std::string& name, const std::string& value) const {
    try {
        o.handler(name, value);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

bool Parser::parse(int argc, char** argv, int first) {
    size_t next_positional = 0;
    bool options_done = false;
    for (int i = first; i < argc; ++i) {
        const std::string arg = argv[i];
        if (options_done || arg.size() < 2 || arg[0] != '-') {
            if (next_positional < positionals_.size()) *positionals_[next_positional++].target = arg;
            else if (rest_) rest_->push_back(arg);
            else throw UsageError("unexpected argument '" + arg + "'");
            continue;
        }
        if (arg == "--") {
            options_done = true;
            continue;
        }
        if (arg == "-h" || arg == "--help") {
            std::fputs(help().c_str(), stdout);
            return false;
        }
        if (arg == "--quiet") {
            quiet_ = true;
            continue;
        }
        if (arg == "--version") {
            std::printf("%s (isoplane %s)\n", tool_.c_str(), version());
            return false;
        }
        const size_t eq = arg.rfind("--", 0) == 0 ? arg.find('=') : std::string::npos;
        const std::string name = arg.substr(0, eq);
        const Option* o = find(name);
        if (!o) throw UsageError("unknown option '" + name + "'");
        if (o->metavar.empty()) {
            if (eq != std::string::npos) throw UsageError("option " + name + " takes no value");
            take(*o, name, "");
        } else if (eq != std::string::npos) {
            take(*o, name, arg.substr(eq + 1));
        } else {
            if (i + 1 >= argc) throw UsageError("option " + name + " needs a value (" + o->metavar + ")");
            take(*o, name, argv[++i]);
        }
    }
    for (size_t k = next_positional; k < positionals_.size(); ++k)
        if (positionals_[k].required) throw UsageError("no " + positionals_[k].metavar + " given");
    g_quiet = quiet_;
    return true;
}

std::string Parser::help() const {
    std::string out;
    size_t start = 0;
    for (size_t nl; (nl = synopsis_.find('\n', start)) != std::string::npos || start < synopsis_.size();) {
        if (nl == std::string::npos) nl = synopsis_.size();
        out += (start == 0 ? "usage: " : "       ") + synopsis_.substr(start, nl - start) + "\n";
        start = nl + 1;
    }
    if (!description_.empty()) out += description_ + (description_.back() == '\n' ? "" : "\n");
    out += "options:\n" + optionRows();
    if (!epilog_.empty()) out += epilog_ + (epilog_.back() == '\n' ? "" : "\n");
    return out;
}

std::string Parser::optionRows() const {
    std::string out;
    std::vector<std::pair<std::string, std::string>> rows;
    for (const Option& o : options_) {
        std::string help = o.help;
        for (size_t k = 1; k < o.names.size(); ++k) help += (k == 1 ? " (also " : ", ") + o.names[k];
        if (o.names.size() > 1) help += ")";
        rows.push_back({o.names[0] + (o.metavar.empty() ? "" : " " + o.metavar), help});
    }
    rows.push_back({"--quiet", "no progress line, notes or summaries on standard error"});
    rows.push_back({"-h, --help", "this text"});
    rows.push_back({"--version", "the program's name and isoplane version"});
    size_t width = 0;
    for (const auto& row : rows) width = std::max(width, std::min<size_t>(row.first.size(), 20));
    const std::string indent = "\n" + std::string(width + 4, ' ');
    for (const auto& row : rows) {
        // The help column starts two spaces after the widest name; a longer name gets a line
        // of its own.
        out += "  " + row.first;
        out += row.first.size() > width ? indent : std::string(width - row.first.size() + 2, ' ');
        for (char c : row.second) out += c == '\n' ? indent : std::string(1, c);
        out += "\n";
    }
    return out;
}

int runTool(const char* tool, int argc, char** argv, int (*body)(int, char**)) {
    try {
        return body(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "%s: %s (see %s --help)\n", tool, e.what(), tool);
        return kExitUsage;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", tool, e.what());
        return kExitFailure;
    }
}

void warn(const std::string& tool, const std::string& text) {
    std::fprintf(stderr, "%s: warning: %s\n", tool.c_str(), text.c_str());
}

struct Progress::State {
    std::string tool, what;
    uint64_t total = 0;
    bool live = false, shown = false;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last;
    std::mutex mutex;
};

Progress::Progress(std::string tool, std::string what, uint64_t total) : state_(new State) {
    state_->tool = std::move(tool);
    state_->what = std::move(what);
    state_->total = total;
    state_->live = !quiet() && isatty(2);
}

void Progress::finish() {
    if (!state_) return;
    if (state_->shown) std::fputs("\r\033[K", stderr);
    delete state_;
    state_ = nullptr;
}

void Progress::update(uint64_t done, uint64_t total) {
    State* state = state_;
    if (!state || !state->live) return;
    State& s = *state;
    std::unique_lock<std::mutex> lock(s.mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is printing; its line is as good
    if (total) s.total = total;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - s.start).count();
    if (elapsed < 2.0 || (s.shown && std::chrono::duration<double>(now - s.last).count() < 0.2)) return;
    s.last = now;
    s.shown = true;
    const double share = s.total ? double(std::min(done, s.total)) / double(s.total) : 0;
    char left[48] = "";
    if (share > 0.01) std::snprintf(left, sizeof left, ", %.0f s left", elapsed * (1 - share) / share);
    std::fprintf(stderr, "\r\033[K%s: %s %.0f%% (%llu/%llu)%s", s.tool.c_str(), s.what.c_str(), 100 * share,
                 (unsigned long long)done, (unsigned long long)s.total, left);
    std::fflush(stderr);
}

std::function<void(uint64_t, uint64_t)> Progress::callback() {
    return [this](uint64_t done, uint64_t total) { update(done, total); };
}

}  // namespace cli
}  // namespace isoplane
