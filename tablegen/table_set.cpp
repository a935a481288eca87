// SPDX-License-Identifier: BSD-3-Clause
// Generation and writing of a set of table files as one graph of tasks (tablegen/table_set.h).
#include "tablegen/table_set.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>

#include "common/large_array.h"
#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/table/table_writer.h"
#include "tablegen/generate.h"
#include "runtime/sha256.h"

namespace isoplane {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Entries per fit task, counted on an upper bound of the entry count known before the
// enumeration (so that the tasks can be set up front): r = 10 exact48 gives 63 tasks of 35 000.
constexpr uint64_t kFitChunk = uint64_t(1) << 16;

uint64_t entryBound(Scheme scheme, int r) {
    if (scheme != Scheme::Full) return PaperIndexer(r).entryCount();
    uint64_t n = 1;
    for (int i = 0; i < 8; ++i) n *= uint64_t(r);
    return n;
}

// Priorities: the larger r first, its work being the largest and its chain of stages the longest;
// within one r the later stages first, so that a file's data is written and released as soon as
// it can be. The run then ends on the small tables' short tasks, with both workers busy till then.
enum Stage : int64_t { kEnumerate = 0, kFit = 1, kEncode = 2, kWrite = 3 };

// One file: its entries (written by the fit tasks, in huge pages, never zero-filled) and its
// geometry, flags and residual sections.
struct FileWork {
    TableParameters params;
    LargeArray<Isoplane> geometry;
    LargeArray<uint8_t> flags;
    LargeArray<float> residuals;
    std::vector<SectionPayload> sections;
    std::atomic<size_t> fits_left{0};
};

// One r: the enumeration its files point into, its remap section (the same for every method,
// so encoded once) and its files.
struct RangeWork {
    int r = 0;
    double level = 0;
    size_t fit_tasks = 0;  // per file
    SchemeEnumeration enumeration;
    SectionPayload remap;
    std::vector<FileWork> files;
    std::atomic<size_t> files_left{0};
};

// The graph of one writeTableSet call and what its tasks share; a task touches only its own
// r's and file's parts, and the counters that say which task finishes a file or an r.
class SetRun {
public:
    SetRun(const TableSetRequest& q, std::function<void()> step) : q_(q), step_(std::move(step)) {}

    std::vector<WrittenTable> run() {
        for (int r : q_.ranges) addRange(r);
        const int workers = taskWorkers(graph_.size(), q_.threads);
        for (int w = 0; w < workers; ++w) encoders_.push_back(std::make_unique<SectionEncoder>(q_.zstd_level));
        graph_.run(q_.threads);
        chargeTaskTimes();
        return std::move(out_);
    }

private:
    static constexpr size_t kShared = ~size_t(0);  // a task of an r rather than of one file

    // A task charged to file f of range k (kShared: to all of its files equally), timed.
    size_t add(size_t k, size_t f, Stage stage, std::function<void(int)> body) {
        const size_t id = graph_.size();
        owner_.push_back({k, f});
        task_s_.push_back(0);
        return graph_.add(int64_t(ranges_[k]->r) * 4 + stage, [this, id, body = std::move(body)](int worker) {
            const auto start = std::chrono::steady_clock::now();
            body(worker);
            task_s_[id] = secondsSince(start);
        });
    }

    void addRange(int r) {
        const size_t k = ranges_.size();
        ranges_.push_back(std::make_unique<RangeWork>());
        RangeWork& w = *ranges_.back();
        w.r = r;
        w.level = q_.have_level ? q_.level : midpointLevel(r);
        w.fit_tasks = size_t((entryBound(q_.scheme, r) + kFitChunk - 1) / kFitChunk);
        w.files = std::vector<FileWork>(q_.methods.size());
        w.files_left = w.files.size();
        const size_t enumerate = add(k, kShared, kEnumerate, [this, &w](int) { enumerateRange(w); });
        const size_t remap = add(k, kShared, kEncode, [this, &w](int worker) {
            if (w.remap.data) encoders_[worker]->encode(w.remap);
        });
        graph_.addPrerequisite(remap, enumerate);
        for (size_t f = 0; f < w.files.size(); ++f) {
            out_.push_back(WrittenTable{});
            addFile(k, f, out_.size() - 1, enumerate, remap);
        }
    }

    // The fits of file f in fit_tasks ranges of entries, its three sections' encodings once they
    // are all done, and its write once the remap is encoded too.
    void addFile(size_t k, size_t f, size_t index, size_t enumerate, size_t remap) {
        RangeWork& w = *ranges_[k];
        FileWork& file = w.files[f];
        std::vector<size_t> fits, encodings;
        for (size_t c = 0; c < w.fit_tasks; ++c) {
            fits.push_back(add(k, f, kFit, [this, &w, &file, f, c](int) { fitEntries(w, file, q_.methods[f], c); }));
            graph_.addPrerequisite(fits.back(), enumerate);
        }
        for (size_t s = 0; s < 3; ++s) {
            encodings.push_back(
                add(k, f, kEncode, [this, &file, s](int worker) { encoders_[worker]->encode(file.sections[s]); }));
            for (size_t fit : fits) graph_.addPrerequisite(encodings.back(), fit);
        }
        const size_t write = add(k, f, kWrite, [this, &w, &file, index](int) { writeFile(w, file, out_[index]); });
        for (size_t e : encodings) graph_.addPrerequisite(write, e);
        graph_.addPrerequisite(write, remap);
        WrittenTable& t = out_[index];
        t.r = w.r;
        t.method = q_.methods[f];
        t.scheme = q_.scheme;
        t.level = w.level;
        t.name = standardTableName(t.r, t.method, t.scheme, t.level);
        t.path = q_.out_dir + "/" + t.name;
    }

    // The enumeration, and every file's arrays and sections (pointing into them, not encoded).
    void enumerateRange(RangeWork& w) {
        w.enumeration = enumerateScheme(q_.scheme, w.r, 1);
        const SchemeEnumeration& e = w.enumeration;
        // The remap section as tableSections makes it for every file (whatever the method), kept
        // apart to be encoded once.
        if (!e.remap.empty()) {
            const TableParameters any = tableParameters(e, Method::EdgeCrossings, w.level);
            w.remap = tableSections(any, nullptr, nullptr, nullptr, &e.remap).back();
        }
        for (size_t f = 0; f < w.files.size(); ++f) {
            FileWork& file = w.files[f];
            file.params = tableParameters(e, q_.methods[f], w.level);
            file.geometry = LargeArray<Isoplane>(e.entries);
            file.flags = LargeArray<uint8_t>(e.entries);
            file.residuals = LargeArray<float>(e.entries);
            file.sections =
                tableSections(file.params, file.geometry.data(), file.flags.data(), file.residuals.data(), nullptr);
            file.fits_left = w.fit_tasks;
        }
    }

    void fitEntries(const RangeWork& w, FileWork& file, Method method, size_t c) {
        const uint64_t n = w.enumeration.entries, begin = n * c / w.fit_tasks, end = n * (c + 1) / w.fit_tasks;
        computeEntries(w.enumeration, method, w.level, begin, end,
                       EntryArrays{file.geometry.data(), file.flags.data(), file.residuals.data()});
        if (--file.fits_left == 0) step_();
    }

    // Lays the file out, hashes it and writes it from the sections where they are, then releases
    // its memory (and its r's, after the r's last file).
    void writeFile(RangeWork& w, FileWork& file, WrittenTable& t) {
        std::vector<const SectionPayload*> sections;
        for (const SectionPayload& s : file.sections) sections.push_back(&s);
        if (w.remap.data) sections.push_back(&w.remap);
        const TableFileLayout layout = layOutTableFile(file.params, sections, t.path);
        Sha256 hash;
        for (const FilePiece& piece : layout.pieces) hash.update(piece.data, piece.size);
        t.sha256 = hash.hexDigest();
        t.bytes = layout.bytes;
        t.entries = file.params.entry_count;
        writeFileAtomically(t.path, layout.pieces, "table file");
        file.geometry.reset(), file.flags.reset(), file.residuals.reset();
        file.sections.clear();
        if (--w.files_left == 0) {
            w.enumeration = SchemeEnumeration{};
            w.remap = SectionPayload{};
        }
        step_();
    }

    // Each file's seconds: its own tasks' times plus an equal share of its r's shared tasks.
    void chargeTaskTimes() {
        size_t first = 0;
        for (size_t k = 0; k < ranges_.size(); ++k, first += q_.methods.size())
            for (size_t id = 0; id < task_s_.size(); ++id) {
                if (owner_[id].first != k) continue;
                if (owner_[id].second != kShared) out_[first + owner_[id].second].seconds += task_s_[id];
                else
                    for (size_t f = 0; f < q_.methods.size(); ++f)
                        out_[first + f].seconds += task_s_[id] / double(q_.methods.size());
            }
    }

    const TableSetRequest& q_;
    std::function<void()> step_;
    std::vector<std::unique_ptr<RangeWork>> ranges_;
    std::vector<WrittenTable> out_;                          // r, then method
    std::vector<std::unique_ptr<SectionEncoder>> encoders_;  // one per worker
    TaskGraph graph_;
    std::vector<std::pair<size_t, size_t>> owner_;  // (range, file or kShared) of each task
    std::vector<double> task_s_;                    // each task's duration
};

}  // namespace

std::vector<WrittenTable> writeTableSet(const TableSetRequest& q,
                                        const std::function<void(uint64_t, uint64_t)>& progress) {
    // Everything generateTable would refuse, refused before anything is written.
    for (int r : q.ranges) {
        checkScheme(q.scheme, r);
        checkTableLevel(q.scheme, r, q.have_level ? q.level : midpointLevel(r));
    }
    // Progress counts two steps per file: its entries computed, then its file written.
    const uint64_t steps = 2 * q.ranges.size() * q.methods.size();
    std::atomic<uint64_t> done{0};
    SetRun set(q, [&] {
        const uint64_t now = ++done;
        if (progress) progress(now, steps);
    });
    return set.run();
}

std::string manifestText(const std::vector<WrittenTable>& tables) {
    std::string text = "# file\tr\tmethod\tscheme\tlevel\tentries\tbytes\tsha256\n";
    for (const WrittenTable& t : tables) {
        char row[640];
        std::snprintf(row, sizeof row, "%s\t%d\t%s\t%s\t%g\t%llu\t%llu\t%s\n", t.name.c_str(), t.r, methodName(t.method),
                      schemeName(t.scheme), t.level, (unsigned long long)t.entries, (unsigned long long)t.bytes,
                      t.sha256.c_str());
        text += row;
    }
    return text;
}

}  // namespace isoplane
