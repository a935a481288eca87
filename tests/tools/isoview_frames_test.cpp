// SPDX-License-Identifier: BSD-3-Clause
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
    std::promise<void> started, release;
    std::shared_future<void> gate = release.get_future().share();
    FrameRequest first = request("a", 1, &renders);
    first.render = [&renders, &started, gate] {
        started.set_value();
        gate.wait();
        ++renders;
        FrameResult out;
        out.body = "a:1";
        return out;
    };
    auto busy = std::async(std::launch::async, [&] { return worker.submit(std::move(first)); });
    started.get_future().wait();  // seq 1 is rendering: 2 and 3 both wait for it
    auto waiting = std::async(std::launch::async, [&] { return worker.submit(request("a", 2, &renders)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    auto newest = std::async(std::launch::async, [&] { return worker.submit(request("a", 3, &renders)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    release.set_value();
    CHECK(busy.get().body == "a:1");
    const FrameResult dropped = waiting.get();
    CHECK(dropped.status == 409);  // superseded by 3 or, had it come after 3, stale
    const FrameResult last = newest.get();
    CHECK(last.status == 200);
    CHECK(last.body == "a:3");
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
    std::promise<void> started, release;
    std::shared_future<void> gate = release.get_future().share();
    FrameRequest first = request("a", 1, &renders);
    first.render = [&started, gate] {
        started.set_value();
        gate.wait();
        return FrameResult();
    };
    auto busy = std::async(std::launch::async, [&] { return worker.submit(std::move(first)); });
    started.get_future().wait();
    auto waiting = std::async(std::launch::async, [&] { return worker.submit(request("b", 1, &renders)); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    auto stopped = std::async(std::launch::async, [&] { worker.stop(); });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    release.set_value();  // the render running finishes
    stopped.get();
    CHECK(busy.get().status == 200);
    CHECK(waiting.get().status == 503);
    CHECK(worker.submit(request("c", 1, &renders)).status == 503);
    CHECK(renders == 0);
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

TEST_CASE("the idle task runs once after each frame, when no request comes") {
    FrameWorker worker;
    std::atomic<int> renders{0}, idle{0};
    worker.setIdleTask([&idle] { ++idle; }, std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    CHECK(idle == 0);  // no frame yet
    CHECK(worker.submit(request("a", 1, &renders)).status == 200);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    CHECK(idle == 1);
    CHECK(worker.submit(request("a", 2, &renders)).status == 200);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    CHECK(idle == 2);
}
