// SPDX-License-Identifier: BSD-3-Clause
// isorender-mpi under mpirun (docs/design/distributed.md): on 1 to 4 processes it gives isorender's image
// byte for byte, in both pipelines, for views whose slab order runs either way along z, for every
// way of reading a slab (generated, mapped NRRD, HDF5 hyperslab), with processes that own no cells
// or no surface; and every fault ends the job with a message from every process, never a hang.
#include <catch2/catch.hpp>
#include <dirent.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/run_checked.h"
#include "tests/tools/volume_files.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

const std::string kIsorender = ISORENDER_EXE;
const auto tables = isoplane_test::processTablesDir;
const std::string kIsorenderMpi = ISORENDER_MPI_EXE;
// Each job is bounded: a hang fails the test (status 124, or 137 when mpiexec ignores the
// TERM and is killed 5 s later) instead of stalling the suite.
const std::string kMpirun = "timeout -k 5 60 " MPIEXEC_EXE " --oversubscribe";

std::string common() { return " --r 4 --threads 1 --tables " + tables(); }

// An image as isorender-mpi and isorender write it: the raw float image and the PNG.
struct Files {
    std::vector<unsigned char> raw, png;
    bool operator==(const Files& o) const { return raw == o.raw && png == o.png; }
};

std::string outputs(const std::string& stem) {
    const std::string dir = isoplane_test::processTempDir();
    std::remove((dir + "/" + stem + ".rgba").c_str());
    std::remove((dir + "/" + stem + ".png").c_str());
    return " --raw-out " + dir + "/" + stem + ".rgba -o " + dir + "/" + stem + ".png";
}

Files readOutputs(const std::string& stem) {
    const std::string dir = isoplane_test::processTempDir();
    return {isoplane_test::readBytes(dir + "/" + stem + ".rgba"), isoplane_test::readBytes(dir + "/" + stem + ".png")};
}

// isorender's files of input with args.
Files single(const std::string& input, const std::string& args) {
    const Run r = run(kIsorender + " " + input + common() + " " + args + outputs("single") + " 2>&1");
    INFO(r.output);
    REQUIRE(r.status == 0);
    return readOutputs("single");
}

Run mpi(int processes, const std::string& input, const std::string& args) {
    return run(kMpirun + " -np " + std::to_string(processes) + " " + kIsorenderMpi + " " + input + common() + " " +
               args + " 2>&1");
}

// isorender-mpi's files on `processes` processes. Writing the PNG and the raw image in one run
// checks both conversions (each tile's owner converts its pixels for both files).
Files distributed(int processes, const std::string& input, const std::string& args) {
    const Run r = mpi(processes, input, args + outputs("mpi"));
    INFO(r.output);
    REQUIRE(r.status == 0);
    return readOutputs("mpi");
}

// The sum of the numbers after every "key": in text (the processes' members of --stats).
double sumOf(const std::string& text, const std::string& key) {
    const std::string tag = "\"" + key + "\":";
    double sum = 0;
    for (size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1))
        sum += std::strtod(text.c_str() + at + tag.size(), nullptr);
    return sum;
}

void requireSameOn1To4(const std::string& input, const std::string& args) {
    const Files expected = single(input, args);
    REQUIRE(expected.raw.size() > 100);
    REQUIRE(expected.png.size() > 50);
    for (int n = 1; n <= 4; ++n) {
        INFO(input << " " << args << " on " << n << " processes");
        const Files got = distributed(n, input, args);
        CHECK(got.raw == expected.raw);
        CHECK(got.png == expected.png);
    }
}

// A 32^3 uint8 raw volume holding a ball of radius 5 around (15, 15, 6): the slabs above z = 12
// hold no surface.
std::string lowBallRaw() {
    const std::string path = isoplane_test::processTempDir() + "/lowball.raw";
    std::vector<unsigned char> bytes;
    for (int z = 0; z < 32; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const double d = std::sqrt((x - 15.0) * (x - 15.0) + (y - 15.0) * (y - 15.0) + (z - 6.0) * (z - 6.0));
                bytes.push_back((unsigned char)(std::max(0.0, std::min(255.0, 128 - (d - 5) * 30))));
            }
    isoplane_test::writeBytes(path, bytes);
    return path;
}

// A 48^3 uint8 raw volume holding three balls of radius 7 stacked along z and shifted a little
// in x and y, so that each hides part of the next from every view along z: processes behind
// change pixels in the tiles the ones in front own, and the tiles have several owners.
std::string stackedBallsRaw() {
    const std::string path = isoplane_test::processTempDir() + "/stacked.raw";
    std::vector<unsigned char> bytes;
    const double centres[3][3] = {{20, 22, 9}, {24, 24, 24}, {28, 25, 39}};
    for (int z = 0; z < 48; ++z)
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x) {
                double d = 1e9;
                for (const auto& c : centres)
                    d = std::min(d, std::sqrt((x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2])));
                bytes.push_back((unsigned char)(std::max(0.0, std::min(255.0, 128 - (d - 7) * 30))));
            }
    isoplane_test::writeBytes(path, bytes);
    return path + " --raw-dims 48,48,48 --raw-type uint8";
}

// 32^3 uint8 samples of a ball around the centre, as an HDF5 dataset chunked in 4-plane chunks
// and deflated; with corrupt_last, the last chunk's bytes are overwritten, so that only a process
// reading planes 28..31 fails.
std::string chunkedHdf5(const std::string& name, bool corrupt_last) {
    const std::string path = isoplane_test::processTempDir() + "/" + name + ".h5";
    std::vector<unsigned char> samples;
    for (int z = 0; z < 32; ++z)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const double d = std::sqrt((x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5));
                samples.push_back((unsigned char)(std::max(0.0, std::min(255.0, 128 - (d - 11) * 30))));
            }
    const hsize_t dims[3] = {32, 32, 32}, chunk[3] = {4, 32, 32};
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 3, chunk);
    H5Pset_deflate(dcpl, 6);
    const hid_t space = H5Screate_simple(3, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "ball", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(d >= 0);
    REQUIRE(H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, samples.data()) >= 0);
    haddr_t addr = 0;
    hsize_t size = 0;
    if (corrupt_last) {
        hsize_t offset[3];
        unsigned filter_mask = 0;
        REQUIRE(H5Dget_chunk_info(d, space, 7, offset, &filter_mask, &addr, &size) >= 0);
        REQUIRE(offset[0] == 28);
    }
    H5Dclose(d);
    H5Sclose(space);
    H5Pclose(dcpl);
    H5Fclose(f);
    if (corrupt_last) {
        std::vector<unsigned char> bytes = isoplane_test::readBytes(path);
        REQUIRE(addr + size <= bytes.size());
        for (hsize_t i = 0; i < size; ++i) bytes[size_t(addr + i)] = (unsigned char)(0x5a ^ i);
        isoplane_test::writeBytes(path, bytes);
    }
    return path + ":/ball";
}

// A /proc file's text; empty when the process has gone.
std::string procText(const std::string& path) {
    std::string text;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        char buf[4096];
        for (size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
        std::fclose(f);
    }
    return text;
}

// The processes whose parent is `parent` (/proc/PID/stat's fourth field).
std::vector<pid_t> childrenOf(pid_t parent) {
    std::vector<pid_t> out;
    DIR* proc = opendir("/proc");
    if (!proc) return out;
    while (const dirent* e = readdir(proc)) {
        const pid_t pid = pid_t(std::atoi(e->d_name));
        if (pid <= 0) continue;
        const std::string text = procText("/proc/" + std::to_string(pid) + "/stat");
        const size_t close = text.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream rest(text.substr(close + 2));
        char state = 0;
        long ppid = 0;
        rest >> state >> ppid;
        if (ppid == long(parent)) out.push_back(pid);
    }
    closedir(proc);
    return out;
}

// The MPI rank of a process, from its environment (Open MPI's OMPI_COMM_WORLD_RANK); -1 if none.
int rankOf(pid_t pid) {
    std::istringstream env(procText("/proc/" + std::to_string(pid) + "/environ"));
    const std::string key = "OMPI_COMM_WORLD_RANK=";
    for (std::string entry; std::getline(env, entry, '\0');)
        if (entry.rfind(key, 0) == 0) return std::atoi(entry.c_str() + key.size());
    return -1;
}

// Whether the process exists and has not exited (a zombie has, its parent gone).
bool running(pid_t pid) {
    const std::string text = procText("/proc/" + std::to_string(pid) + "/stat");
    const size_t close = text.rfind(')');
    return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z' && text[close + 2] != 'X';
}

// Whether the process runs a thread named `name` (/proc/PID/task/TID/comm).
bool hasThread(pid_t pid, const std::string& name) {
    const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
    DIR* dir = opendir(tasks.c_str());
    if (!dir) return false;
    bool found = false;
    while (const dirent* e = readdir(dir)) {
        if (e->d_name[0] == '.') continue;
        found |= procText(tasks + "/" + e->d_name + "/comm") == name + "\n";
    }
    closedir(dir);
    return found;
}

// CPU seconds (user + system) a process has used so far.
double cpuSeconds(pid_t pid) {
    const std::string text = procText("/proc/" + std::to_string(pid) + "/stat");
    const size_t close = text.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream rest(text.substr(close + 2));
    std::string field;
    double ticks = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k)
        if (k >= 14) ticks += std::atof(field.c_str());  // utime, stime
    return ticks / double(sysconf(_SC_CLK_TCK));
}

// A job whose rank `victim` is sent `signal` once the job's heartbeats run (every process is then
// past MPI_Init), or at_once, as soon as it exists: how it ended, how long after the signal, and
// what the others did meanwhile.
struct SignalledJob {
    int status = -1;
    double seconds_after_signal = 0;
    double others_cpu_s = -1;  // the other ranks' CPU over cpu_window_s, starting cpu_after_s after the signal
    bool victim_found = false;
    std::string output;
};

SignalledJob signalRank(int processes, const std::string& args, int victim, int signal, double cpu_after_s = 0,
                        double cpu_window_s = 0, bool at_once = false) {
    using Clock = std::chrono::steady_clock;
    SignalledJob job;
    const std::string log = isoplane_test::processTempDir() + "/signalled.log";
    const std::string command = "exec " + kMpirun + " -np " + std::to_string(processes) + " " + kIsorenderMpi + " " +
                                args + " > " + log + " 2>&1";
    const pid_t shell = fork();
    REQUIRE(shell >= 0);
    if (shell == 0) {
        execl("/bin/sh", "sh", "-c", command.c_str(), (char*)nullptr);
        _exit(127);
    }
    // timeout -> mpirun -> the ranks
    pid_t target = 0;
    std::vector<pid_t> others;
    const auto start = Clock::now();
    while (!target && std::chrono::duration<double>(Clock::now() - start).count() < 30) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        for (pid_t mpirun : childrenOf(shell)) {
            const std::vector<pid_t> ranks = childrenOf(mpirun);
            if (int(ranks.size()) != processes) continue;
            others.clear();
            for (pid_t p : ranks) {
                if (rankOf(p) == victim && (at_once || hasThread(p, "heartbeat"))) target = p;
                else if (rankOf(p) != victim) others.push_back(p);
            }
        }
    }
    job.victim_found = target != 0;
    const auto signalled = Clock::now();
    if (target) kill(target, signal);
    if (cpu_window_s > 0 && target) {
        std::this_thread::sleep_for(std::chrono::duration<double>(cpu_after_s));
        double before = 0, after = 0;
        for (pid_t p : others) before += cpuSeconds(p);
        std::this_thread::sleep_for(std::chrono::duration<double>(cpu_window_s));
        for (pid_t p : others) after += cpuSeconds(p);
        job.others_cpu_s = after - before;
    }
    int wstatus = 0;
    waitpid(shell, &wstatus, 0);
    job.seconds_after_signal = std::chrono::duration<double>(Clock::now() - signalled).count();
    job.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
    // mpirun's SIGKILL of a stopped rank lands a moment after mpirun itself may have exited; on a
    // loaded machine that moment can be long, so a rank counts as left behind only if it outlives
    // a grace period after the job.
    for (int waited_ms = 0; target && running(target) && waited_ms < 3000; waited_ms += 50)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (target && running(target)) {  // left behind by mpirun: not this test's to keep
        job.output += "[the signalled process was still there after the job]\n";
        kill(target, SIGKILL);
    }
    const std::vector<unsigned char> text = isoplane_test::readBytes(log);
    job.output += std::string(text.begin(), text.end());
    return job;
}

}  // namespace

TEST_CASE("isorender-mpi on 1 to 4 processes gives isorender's image byte for byte") {
    // Elevation 20 looks down (slabs front to back from the top), -35 and the direction +z up.
    for (const char* args : {"", "--paper", "--view 30,-35 --normals gradient", "--paper --view-dir 0.2,0.1,1",
                             "--view 200,50 --composite add --normals central"})
        requireSameOn1To4("builtin:sphere:40", args);
}

TEST_CASE("isorender-mpi: hidden surfaces, many tiles, a background and 16-bit PNGs give the same files") {
    const std::string stacked = stackedBallsRaw() + " --iso 128";
    requireSameOn1To4(stacked, "--view-dir 0.1,0.05,-1 --scale 3");
    requireSameOn1To4(stacked, "--view-dir -0.1,0,1 --scale 3 --paper --png16");
    requireSameOn1To4(stacked, "--view 40,60 --scale 2 --background 0.2,0.3,0.4");
    const Run stats = mpi(4, stacked, "--view-dir 0.1,0.05,-1 --scale 3 --stats" + outputs("stats"));
    REQUIRE(stats.status == 0);
    // Processes behind send changes to the owners of the tiles they share with those in front.
    for (const char* field : {"\"events_sent\":", "\"tiles_owned\":", "\"classify_s\":", "\"convert_s\":"})
        CHECK_THAT(stats.output, Catch::Contains(field));
    CHECK(sumOf(stats.output, "events_sent") > 0);
    CHECK(sumOf(stats.output, "tiles_owned") > 0);
}

TEST_CASE("isorender-mpi reads mapped NRRD slabs and HDF5 hyperslabs into the same image") {
    // 11 cells along z: two blocks, so processes 2 and 3 own no cells.
    const std::string nrrd = isoplane_test::distanceVolume("mpi_distance", 0);
    requireSameOn1To4(nrrd, "--iso 4");
    requireSameOn1To4(chunkedHdf5("ball", false), "--iso 128 --view 60,-20");
}

TEST_CASE("isorender-mpi: slabs without surface contribute nothing, and the image stays equal") {
    const std::string raw = lowBallRaw() + " --raw-dims 32,32,32 --raw-type uint8 --iso 128";
    requireSameOn1To4(raw, "");
    requireSameOn1To4(raw, "--paper --view 10,-70");
    const Run stats = mpi(4, raw, "--stats -o " + isoplane_test::processTempDir() + "/lowball.png");
    REQUIRE(stats.status == 0);
    CHECK_THAT(stats.output, Catch::Contains("\"rank\":3,\"cells_z\":[24,31]"));
    const size_t last = stats.output.find("\"rank\":3,");
    REQUIRE(last != std::string::npos);
    const std::string rank3 = stats.output.substr(last, stats.output.find('}', last) - last);
    CHECK_THAT(rank3, Catch::Contains("\"surface_cells\":0,"));
    for (const char* field : {"\"render_s\":", "\"cells\":", "\"bytes_sent\":", "\"composite_s\":", "\"peak_rss_bytes\":"})
        CHECK_THAT(stats.output, Catch::Contains(field));
}

TEST_CASE("isorender-mpi faults end the job with a message from every process") {
    const std::string out = " -o " + isoplane_test::processTempDir() + "/never.png";
    SECTION("an unreadable file") {
        const Run r = mpi(3, "/nonexistent/volume.nhdr", out);
        CHECK(r.status != 0);
        CHECK(r.status != 124);
        for (const char* rank : {"rank 0 of 3", "rank 1 of 3", "rank 2 of 3"}) CHECK_THAT(r.output, Catch::Contains(rank));
        CHECK_THAT(r.output, Catch::Contains("/nonexistent/volume.nhdr"));
    }
    SECTION("one process cannot read its part") {
        const Run r = mpi(4, chunkedHdf5("corrupt", true), "--iso 128" + out);
        INFO(r.output);
        CHECK(r.status != 0);
        CHECK(r.status != 124);
        CHECK_THAT(r.output, Catch::Contains("rank 3 of 4: "));
        CHECK_THAT(r.output, Catch::Contains("corrupt"));
        for (const char* rank : {"rank 0 of 4: stopping", "rank 1 of 4: stopping", "rank 2 of 4: stopping"})
            CHECK_THAT(r.output, Catch::Contains(rank));
    }
    SECTION("a volume whose every sample is NaN") {
        const std::string nrrd = isoplane_test::distanceVolume("mpi_all_nan", 1);
        const Run r = mpi(2, nrrd, out);
        CHECK(r.status != 0);
        CHECK(r.status != 124);
        for (const char* rank : {"rank 0 of 2", "rank 1 of 2"}) CHECK_THAT(r.output, Catch::Contains(rank));
        CHECK_THAT(r.output, Catch::Contains("every sample is NaN"));
    }
    SECTION("a destination that cannot be written") {
        const Run r = mpi(2, "builtin:sphere:16", "-o /nonexistent/dir/out.png");
        CHECK(r.status != 0);
        CHECK(r.status != 124);
        CHECK_THAT(r.output, Catch::Contains("/nonexistent/dir/out.png"));
        CHECK_THAT(r.output, Catch::Contains("rank 1 of 2: stopping"));
    }
    SECTION("a bad command line is said once, exit 2") {
        for (const char* bad : {"--frobnicate", "--threads 0", "--timeout -1", "--iso nan", "--r 11", "--composite over",
                                "--surface 60,0.5"}) {
            INFO(bad);
            const Run r = mpi(2, "builtin:sphere:16", bad + out);
            CHECK(r.status == 2);
            const std::string said = "isorender-mpi: ";
            CHECK(r.output.find(said) != std::string::npos);
            CHECK(r.output.find(said) == r.output.rfind(said));
            CHECK_THAT(r.output, Catch::Contains("(see isorender-mpi --help)"));
        }
    }
    SECTION("a table whose answers cannot be right (valid checksums)") {
        for (const char* name : {"nan-normals-crc-valid.iptab", "every-area-zero-crc-valid.iptab"}) {
            INFO(name);
            const Run r = mpi(2, "builtin:sphere:64", std::string("--r 3 --table ") + HOSTILE_FILES_DIR + "/" + name + out);
            CHECK(r.status == 1);
            CHECK_THAT(r.output, Catch::Contains("of 2: ") && Catch::Contains(name) &&
                                     Catch::Contains("check the table with tableaudit"));
        }
    }
    SECTION("a job that outlives --timeout") {
        const Run r = mpi(2, "builtin:sphere:1024", "--timeout 1" + out);
        CHECK(r.status != 0);
        CHECK(r.status != 124);
        CHECK_THAT(r.output, Catch::Contains("no result after 1 s"));
    }
}

TEST_CASE("isorender-mpi refuses processes given different command lines, naming the option") {
    const std::string dir = isoplane_test::processTempDir();
    const std::string base = "builtin:sphere:24" + common();
    // mpirun's MPMD form: one command line per group of processes.
    auto mpmd = [&](const std::string& a, const std::string& b) {
        return run(kMpirun + " -np 1 " + kIsorenderMpi + " " + base + " " + a + " : -np 2 " + kIsorenderMpi + " " +
                   base + " " + b + " 2>&1");
    };
    const std::string out = " -o " + dir + "/differ.png";
    const struct {
        std::string rank0, others, option;
    } cases[] = {{"--iso 100" + out, "--iso 140" + out, "option --iso: '--iso 140' here, '--iso 100' on rank 0"},
                 {"--normals table" + out, "--normals central" + out, "option --normals"},
                 {"--r 4" + out, "--r 5" + out, "option --r"},
                 {"--iso=100" + out, "--iso=101" + out, "option --iso"},
                 {out, "", "option -o: nothing here, '-o " + dir + "/differ.png' on rank 0"},
                 {"", out, "option -o: '-o " + dir + "/differ.png' here, nothing on rank 0"},
                 {out, " --raw-out " + dir + "/differ.rgba", "option "}};
    for (const auto& c : cases) {
        INFO(c.rank0 << " | " << c.others);
        std::remove((dir + "/differ.png").c_str());
        const auto t0 = std::chrono::steady_clock::now();
        const Run r = mpmd(c.rank0, c.others);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        INFO(r.output);
        CHECK(r.status == 2);
        CHECK(seconds < 30);
        CHECK_THAT(r.output, Catch::Contains("rank 1 of 3: the command line differs from rank 0's at " + c.option));
        CHECK_THAT(r.output, Catch::Contains("rank 2 of 3: the command line differs"));
        CHECK_THAT(r.output, Catch::Contains("rank 0 of 3: stopping: rank 1 was given another command line"));
        CHECK(isoplane_test::readBytes(dir + "/differ.png").empty());
    }
    // The same options in the same order run.
    const Run same = mpmd("--iso 100" + out, "--iso 100" + out);
    INFO(same.output);
    CHECK(same.status == 0);
}

TEST_CASE("isorender-mpi refuses processes that would open different tables") {
    const std::string dir = isoplane_test::processTempDir();
    // Without --tables, the table folder is ISOPLANE_TABLES, which differs here.
    const std::string args = "builtin:sphere:24 --r 4 --threads 1 -o " + dir + "/tables.png";
    const Run r = run(kMpirun + " -np 1 -x ISOPLANE_TABLES=" + tables() + " " + kIsorenderMpi + " " + args +
                      " : -np 1 -x ISOPLANE_TABLES=" + dir + "/other-tables " + kIsorenderMpi + " " + args + " 2>&1");
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::Contains("rank 1 of 2: the table file is " + dir + "/other-tables/"));
    CHECK_THAT(r.output, Catch::Contains("every process must use the same table"));
    CHECK_THAT(r.output, Catch::Contains("rank 0 of 2: stopping (opening the table): rank 1 failed"));
}

TEST_CASE("isorender-mpi: a stopped process ends the job within seconds, and the others wait asleep") {
    // Built first, so that the job below spends its time rendering.
    REQUIRE(mpi(1, "builtin:sphere:16", "-o " + isoplane_test::processTempDir() + "/warm.png").status == 0);
    const std::string args = "builtin:sphere:320" + common() + " -o " + isoplane_test::processTempDir() + "/stopped.png";
    SECTION("SIGSTOP: the next process in the ring names it") {
        const SignalledJob job = signalRank(3, args + " --stall-timeout 2", 1, SIGSTOP);
        INFO(job.output);
        REQUIRE(job.victim_found);
        CHECK(job.status != 0);
        CHECK(job.status != 124);
        CHECK(job.seconds_after_signal < 15);
        CHECK_THAT(job.output, Catch::Contains("rank 2 of 3: rank 1 has not been heard from for 2 s"));
        CHECK_THAT(job.output, !Catch::Contains("still there after the job"));
    }
    SECTION("SIGKILL") {
        const SignalledJob job = signalRank(3, args, 1, SIGKILL);
        INFO(job.output);
        REQUIRE(job.victim_found);
        CHECK(job.status != 0);
        CHECK(job.status != 124);
        CHECK(job.seconds_after_signal < 15);
    }
    SECTION("SIGSTOP before MPI has started: the watchdog") {
        const SignalledJob job = signalRank(3, args + " --timeout 6", 1, SIGSTOP, 0, 0, true);
        INFO(job.output);
        REQUIRE(job.victim_found);
        CHECK(job.status != 0);
        CHECK(job.status != 124);
        CHECK(job.seconds_after_signal < 20);
        CHECK_THAT(job.output, Catch::Contains("no result after 6 s"));
    }
    SECTION("waiting for a stopped process costs the others no CPU") {
        // No stall deadline: the others wait in the agreement after their render until --timeout.
        const SignalledJob job = signalRank(3, args + " --stall-timeout 0 --timeout 12", 1, SIGSTOP, 5, 3);
        INFO(job.output);
        REQUIRE(job.victim_found);
        CHECK(job.status == 1);
        CHECK_THAT(job.output, Catch::Contains("no result after 12 s"));
        // Polling, or yielding, would take all the CPU it is given: 6 s of two processes on an
        // idle machine, 0.75 s even with 16 processes ready to run on each core.
        INFO("the waiting processes' CPU over 3 s: " << job.others_cpu_s << " s");
        CHECK(job.others_cpu_s >= 0);
        CHECK(job.others_cpu_s < 0.3);
    }
}
