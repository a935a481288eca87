// isoview's frame worker: a newer request of a client supersedes its waiting one, stale requests
// are refused, two clients are served in turn, and stop() answers whoever waits.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <thread>
#include <vector>

#include "tools/isoview_frames.h"

using namespace isoplane::viewer;

namespace {

FrameRequest request(const std::string& client, uint64_t seq, std::atomic<int>* renders, int sleep_ms = 0) {
    FrameRequest r;
    r.client = client;
    r.seq = seq;
    r.render = [=] {
        std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
        ++*renders;
        FrameResult out;
        out.body = client + ":" + std::to_string(seq);
        return out;
    };
    return r;
}

}  // namespace

TEST_CASE("a newer request of the same client supersedes the waiting one") {
    FrameWorker worker;
    std::atomic<int> renders{0};
    auto busy = std::async(std::launch::async, [&] { return worker.submit(request("a", 1, &renders, 300)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // seq 1 is rendering
    auto waiting = std::async(std::launch::async, [&] { return worker.submit(request("a", 2, &renders)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const FrameResult newest = worker.submit(request("a", 3, &renders));
    CHECK(busy.get().body == "a:1");
    const FrameResult superseded = waiting.get();
    CHECK(superseded.status == 409);
    CHECK_THAT(superseded.body, Catch::Contains("superseded by seq 3"));
    CHECK(newest.status == 200);
    CHECK(newest.body == "a:3");
    CHECK(renders == 2);
    const FrameResult stale = worker.submit(request("a", 3, &renders));
    CHECK(stale.status == 409);
    CHECK_THAT(stale.body, Catch::Contains("stale"));
}

TEST_CASE("two clients both get their frames") {
    FrameWorker worker;
    std::atomic<int> renders{0};
    std::vector<std::future<FrameResult>> results;
    for (int k = 1; k <= 3; ++k) {
        results.push_back(std::async(std::launch::async, [&, k] { return worker.submit(request("a", uint64_t(k), &renders, 50)); }));
        results.push_back(std::async(std::launch::async, [&, k] { return worker.submit(request("b", uint64_t(k), &renders, 50)); }));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    int a_ok = 0, b_ok = 0;
    for (auto& f : results) {
        const FrameResult r = f.get();
        if (r.status == 200) (r.body[0] == 'a' ? a_ok : b_ok)++;
    }
    CHECK(a_ok >= 1);
    CHECK(b_ok >= 1);
}

TEST_CASE("stop answers the waiting requests with 503, and later ones too") {
    FrameWorker worker;
    std::atomic<int> renders{0};
    auto busy = std::async(std::launch::async, [&] { return worker.submit(request("a", 1, &renders, 200)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    auto waiting = std::async(std::launch::async, [&] { return worker.submit(request("b", 1, &renders)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    worker.stop();
    CHECK(busy.get().status == 200);
    CHECK(waiting.get().status == 503);
    CHECK(worker.submit(request("c", 1, &renders)).status == 503);
}

TEST_CASE("a render that throws becomes a 500 with its message") {
    FrameWorker worker;
    FrameRequest r;
    r.client = "a";
    r.seq = 1;
    r.render = []() -> FrameResult { throw std::runtime_error("boom"); };
    const FrameResult out = worker.submit(std::move(r));
    CHECK(out.status == 500);
    CHECK(out.body == "boom");
}
