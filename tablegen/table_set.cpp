// Generation and writing of a set of table files with the work spread over the threads
// (tablegen/table_set.h).
#include "tablegen/table_set.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>

#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/table/table_writer.h"
#include "tablegen/generate.h"
#include "tablegen/sha256.h"

namespace isoplane {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Everything of one r: the enumeration the tables point into, its tables and their sections.
// Held through a unique_ptr so that the pointers into it stay valid.
struct RangeWork {
    int r = 0;
    double level = 0;
    SchemeEnumeration enumeration;
    std::vector<GeneratedTable> tables;             // one per method
    std::vector<std::vector<SectionPayload>> files;  // the sections of each table, pointing into it
    double generate_s = 0;
};

std::unique_ptr<RangeWork> generateRange(const TableSetRequest& q, int r, const std::function<void()>& table_done) {
    auto w = std::make_unique<RangeWork>();
    const auto start = std::chrono::steady_clock::now();
    w->r = r;
    w->level = q.have_level ? q.level : midpointLevel(r);
    w->enumeration = enumerateScheme(q.scheme, r, q.threads);
    for (Method m : q.methods) {
        w->tables.push_back(generateTable(w->enumeration, m, w->level, q.threads));
        table_done();
    }
    for (const GeneratedTable& t : w->tables) w->files.push_back(tableSections(t));
    w->generate_s = secondsSince(start);
    return w;
}

uint64_t rawBytes(const SectionPayload& s) { return s.element_count * s.element_bytes; }

// Compresses and checksums every section of every file, each one task, largest first. The remap
// is the enumeration's, the same for every method of an r, so it is encoded once per r and
// copied. Adds each task's time to its file's entry of `task_s`.
void encodeAll(std::vector<std::unique_ptr<RangeWork>>& ranges, const TableSetRequest& q,
               std::vector<std::vector<double>>& task_s) {
    struct Job {
        SectionPayload* section;
        size_t range, file;
    };
    std::vector<Job> jobs;
    std::vector<SectionPayload*> remap_owner(ranges.size(), nullptr);
    for (size_t k = 0; k < ranges.size(); ++k)
        for (size_t f = 0; f < ranges[k]->files.size(); ++f)
            for (SectionPayload& s : ranges[k]->files[f]) {
                if (s.kind == SectionKind::Remap && remap_owner[k]) continue;
                if (s.kind == SectionKind::Remap) remap_owner[k] = &s;
                jobs.push_back({&s, k, f});
            }
    std::stable_sort(jobs.begin(), jobs.end(),
                     [](const Job& a, const Job& b) { return rawBytes(*a.section) > rawBytes(*b.section); });
    std::vector<double> job_s(jobs.size());
    runTasks(jobs.size(), q.threads, [&](size_t i) {
        const auto start = std::chrono::steady_clock::now();
        encodeSection(*jobs[i].section, q.zstd_level);
        job_s[i] = secondsSince(start);
    });
    for (size_t i = 0; i < jobs.size(); ++i) task_s[jobs[i].range][jobs[i].file] += job_s[i];
    for (size_t k = 0; k < ranges.size(); ++k)
        for (auto& file : ranges[k]->files)
            for (SectionPayload& s : file)
                if (s.kind == SectionKind::Remap && &s != remap_owner[k]) s = *remap_owner[k];
}

uint64_t storedBytes(const std::vector<SectionPayload>& file) {
    uint64_t n = 0;
    for (const SectionPayload& s : file) n += s.codec == SectionCodec::None ? rawBytes(s) : s.encoded.size();
    return n;
}

}  // namespace

std::vector<WrittenTable> writeTableSet(const TableSetRequest& q,
                                        const std::function<void(uint64_t, uint64_t)>& progress) {
    // Progress counts two steps per file: its table generated, then its file written.
    const uint64_t steps = 2 * q.ranges.size() * q.methods.size();
    std::atomic<uint64_t> done{0};
    auto step = [&] {
        const uint64_t now = ++done;
        if (progress) progress(now, steps);
    };
    std::vector<std::unique_ptr<RangeWork>> ranges;
    for (int r : q.ranges) ranges.push_back(generateRange(q, r, step));
    std::vector<std::vector<double>> task_s(ranges.size(), std::vector<double>(q.methods.size(), 0.0));
    encodeAll(ranges, q, task_s);

    // Every file laid out, hashed and written, each one task, largest first.
    std::vector<WrittenTable> out;
    std::vector<std::pair<size_t, size_t>> order;  // (range, file) of each entry of `out`
    for (size_t k = 0; k < ranges.size(); ++k)
        for (size_t f = 0; f < q.methods.size(); ++f) {
            WrittenTable t;
            t.r = ranges[k]->r;
            t.method = q.methods[f];
            t.scheme = q.scheme;
            t.level = ranges[k]->level;
            t.entries = ranges[k]->enumeration.entries;
            t.name = standardTableName(t.r, t.method, t.scheme, t.level);
            t.path = q.out_dir + "/" + t.name;
            out.push_back(t);
            order.push_back({k, f});
        }
    std::vector<size_t> by_size(out.size());
    for (size_t i = 0; i < by_size.size(); ++i) by_size[i] = i;
    auto size_of = [&](size_t i) { return storedBytes(ranges[order[i].first]->files[order[i].second]); };
    std::stable_sort(by_size.begin(), by_size.end(), [&](size_t a, size_t b) { return size_of(a) > size_of(b); });
    runTasks(by_size.size(), q.threads, [&](size_t j) {
        const auto start = std::chrono::steady_clock::now();
        const size_t i = by_size[j];
        RangeWork& w = *ranges[order[i].first];
        const std::vector<uint8_t> bytes =
            encodeTableFile(w.tables[order[i].second].params, w.files[order[i].second], q.zstd_level, out[i].path);
        Sha256 hash;
        hash.update(bytes.data(), bytes.size());
        out[i].sha256 = hash.hexDigest();
        out[i].bytes = bytes.size();
        writeFileAtomically(out[i].path, bytes, "table file");
        task_s[order[i].first][order[i].second] += secondsSince(start);
        step();
    });
    for (size_t i = 0; i < out.size(); ++i)
        out[i].seconds = ranges[order[i].first]->generate_s / double(q.methods.size()) +
                         task_s[order[i].first][order[i].second];
    return out;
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
