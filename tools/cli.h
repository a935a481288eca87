// SPDX-License-Identifier: BSD-3-Clause
// The command-line parser every isoplane program shares, so that they all behave alike
// (docs/guide/tools.md): -h/--help and --version answered (exit 0), --quiet, "--name VALUE" and
// "--name=VALUE", every numeric value checked (not a number, NaN, negative, out of range) with
// the option's name in the message, usage errors reported with exit status 2 and failures with 1
// (cli::runTool), the help text built from the options declared, old spellings kept as aliases.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {
namespace cli {

constexpr int kExitFailure = 1;  // the work failed: bad file, failed audit, write error
constexpr int kExitUsage = 2;    // the command line is wrong; nothing was done
constexpr int kMaxThreads = 1024;  // the largest --threads of the table tools (tablegen, tableaudit, tableerror)
// The largest --threads of the renderers (isorender, isoref, isorender-mpi, isoview) and of the
// Python module's threads: the renderer splits an image into at most this many threads' bands.
constexpr int kMaxRenderThreads = 256;

// A mistake in the command line. runTool prints it with a pointer to --help and exits 2.
struct UsageError : Error {
    explicit UsageError(const std::string& message) : Error(message) {}
};

// Whether --quiet was given to the parser that ran last (progress lines and notes are off).
bool quiet();

class Parser {
public:
    // synopsis: the usage lines after "usage: " (several separated by '\n', each starting with
    // the tool's name); description: what the tool does, printed after them in --help.
    Parser(std::string tool, std::string synopsis, std::string description = "");

    // `names`: the option's spellings separated by '|', the one --help shows first; the others
    // are accepted aliases ("--raw-header-bytes|--raw-header"). A help text may hold '\n'.
    Parser& flag(const std::string& names, const std::string& help, bool* target);
    Parser& action(const std::string& names, const std::string& help, std::function<void()> on_given);
    // The handler gets the spelling used and the value; an isoplane::Error it throws becomes a
    // UsageError.
    Parser& value(const std::string& names, const std::string& metavar, const std::string& help,
                  std::function<void(const std::string& option, const std::string& value)> handler);
    Parser& text(const std::string& names, const std::string& metavar, const std::string& help, std::string* target);
    // An integer in lo..hi.
    Parser& integer(const std::string& names, const std::string& metavar, const std::string& help, int* target,
                    int lo, int hi);
    // A whole number in lo..hi, also written as 1e6 (hi at most 2^53).
    Parser& count(const std::string& names, const std::string& metavar, const std::string& help, uint64_t* target,
                  uint64_t lo, uint64_t hi);
    // A finite number in lo..hi.
    Parser& number(const std::string& names, const std::string& metavar, const std::string& help, double* target,
                   double lo, double hi);
    // A finite number above 0.
    Parser& positive(const std::string& names, const std::string& metavar, const std::string& help, double* target);
    // The next positional argument goes to *target; `required` ones must be given.
    Parser& positional(const std::string& metavar, std::string* target, bool required = true);
    // Positional arguments after those given to positional() go to *target, in order, instead of
    // being refused.
    Parser& rest(std::vector<std::string>* target);
    // Text printed after the options in --help.
    Parser& epilog(const std::string& text);

    // Parses argv[first..argc). Returns false when -h/--help or --version was answered on
    // standard output (the tool then exits 0); throws UsageError for anything wrong.
    bool parse(int argc, char** argv, int first = 1);
    std::string help() const;
    const std::string& tool() const { return tool_; }

private:
    struct Option {
        std::vector<std::string> names;
        std::string metavar, help;
        std::function<void(const std::string&, const std::string&)> handler;  // metavar empty: no value
    };
    struct Positional {
        std::string metavar;
        std::string* target;
        bool required;
    };
    const Option* find(const std::string& name) const;
    void take(const Option& o, const std::string& name, const std::string& value) const;
    std::string optionRows() const;

    std::string tool_, synopsis_, description_, epilog_;
    std::vector<Option> options_;
    std::vector<Positional> positionals_;
    std::vector<std::string>* rest_ = nullptr;
    bool quiet_ = false;
};

// An option declared once for every program and interface that takes it: its spellings (as
// Parser's `names`), value, help row, the keyword of the Python module that stands for it, and
// how a value is checked and stored in a T. apply gets the spelling used (or the keyword) and the
// value's text ("" for a flag) and throws isoplane::Error "option NAME: ..." on a bad value, so
// that a command line and a Python call are refused with the same words.
template <class T>
struct OptionDecl {
    const char* names;    // "--view", "-o|--output"
    const char* metavar;  // "" for a flag
    std::string help;
    // The Python keyword ("" when Python has none). A flag's keyword is a bool that gives the
    // flag when it is true, or when it is false if keyword_negates ("--no-skip": skip=False).
    const char* keyword;
    void (*apply)(T& target, const std::string& option, const std::string& value);
    bool keyword_negates = false;
};

// Every declaration of `decls` as an option of `p` that stores into target.
template <class T>
void declare(Parser& p, const std::vector<OptionDecl<T>>& decls, T& target) {
    for (const OptionDecl<T>& d : decls) {
        auto apply = d.apply;
        p.value(d.names, d.metavar, d.help,
                [apply, &target](const std::string& option, const std::string& value) { apply(target, option, value); });
    }
}

// The declaration whose Python keyword is `keyword`, or nullptr.
template <class T>
const OptionDecl<T>* findKeyword(const std::vector<OptionDecl<T>>& decls, const std::string& keyword) {
    for (const OptionDecl<T>& d : decls)
        if (keyword == d.keyword) return &d;
    return nullptr;
}

// Strict number parsing, every failure a UsageError naming the option: "option --samples: -5
// is negative", "... 'nan' is not a finite number", "... 1e+30 is outside 1..1e+12".
int parseInteger(const std::string& option, const std::string& text, int lo, int hi);
uint64_t parseCount(const std::string& option, const std::string& text, uint64_t lo, uint64_t hi);
double parseBoundedNumber(const std::string& option, const std::string& text, double lo, double hi);
// A finite number above 0 ("option --clamp-step: 0 is not above 0").
double parsePositiveNumber(const std::string& option, const std::string& text);

// The quantization ranges the project supports, kMinRange..kMaxRange, as every message spells
// them ("2..10"), and the one check of an r given on a command line.
std::string supportedRanges();
int checkRange(const std::string& option, int r);

// "a | b | c" of the names of the first `count` values of an enumeration, for help texts and
// messages, and the value whose name is `text` (UsageError "unknown WHAT 'text' (a, b, c)").
template <class E>
std::string nameList(int count, const char* (*name_of)(E), const char* separator = " | ") {
    std::string out;
    for (int i = 0; i < count; ++i) out += (i ? separator : "") + std::string(name_of(E(i)));
    return out;
}
template <class E>
E parseName(const std::string& option, const char* what, const std::string& text, int count,
            const char* (*name_of)(E)) {
    for (int i = 0; i < count; ++i)
        if (text == name_of(E(i))) return E(i);
    throw UsageError("option " + option + ": unknown " + what + " '" + text + "' (" + nameList(count, name_of, ", ") + ")");
}

// Runs body(argc, argv) and maps what it throws to the exit status: UsageError -> message
// "TOOL: ... (see TOOL --help)" and 2; any other exception -> "TOOL: ..." and 1.
int runTool(const char* tool, int argc, char** argv, int (*body)(int, char**));

// "TOOL: warning: TEXT" on standard error. Warnings say a result may not be what was meant
// (an empty image), so --quiet keeps them.
void warn(const std::string& tool, const std::string& text);

// A progress line on standard error for work that may take longer than about two seconds:
// nothing for the first two seconds, then "TOOL: WHAT 41% (410/1000), 3 s left" rewritten in
// place at most five times a second; off when standard error is not a terminal or with --quiet.
// update() may be called from any thread; finish() (or the destructor) clears the line, and must
// come before the results are printed.
class Progress {
public:
    Progress(std::string tool, std::string what, uint64_t total = 0);
    ~Progress() { finish(); }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    void update(uint64_t done) { update(done, 0); }
    void update(uint64_t done, uint64_t total);  // total 0: the one given before
    void finish();
    // For the libraries' progress hooks: fn(done, total) calls update(done, total).
    std::function<void(uint64_t, uint64_t)> callback();

private:
    struct State;
    State* state_;
};

}  // namespace cli
}  // namespace isoplane
