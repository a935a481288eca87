// SPDX-License-Identifier: BSD-3-Clause
// isoview's frames: one render at a time on one worker thread, and for each client (a browser
// tab) only its newest request waits. A request that a newer one of its client overtakes before
// its render starts is answered at once as superseded, so no queue builds up while the user
// drags; the clients' newest requests are served in turn, so two tabs both get frames.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace isoplane {
namespace viewer {

struct FrameResult {
    int status = 200;          // 200 image, 400 bad request, 409 superseded or stale, 503 stopped or busy
    std::string body;          // the PNG, or the message
    std::string content_type = "text/plain; charset=utf-8";
    std::string stats;         // one line of JSON
    std::string command;       // the isorender command line of the image
};

struct FrameRequest {
    std::string client;  // the tab's id
    uint64_t seq = 0;    // increasing within a client
    std::function<FrameResult()> render;  // run on the worker
};

class FrameWorker {
public:
    static constexpr size_t kMaxClients = 64;

    FrameWorker();
    ~FrameWorker();  // stop()s
    FrameWorker(const FrameWorker&) = delete;
    FrameWorker& operator=(const FrameWorker&) = delete;

    // Blocks until the request's render is done, it is superseded by a newer request of the same
    // client (409), its seq is not above the client's last one (409), there are kMaxClients
    // clients with requests in progress (503), or the worker stops (503).
    FrameResult submit(FrameRequest request);
    // Answers every waiting request with 503 and joins the worker (the render running finishes).
    void stop();
    // Runs `task` on the worker once whenever it has been idle for `after` since its last frame
    // (work that makes the next frames cheaper); a request that comes meanwhile waits for it.
    void setIdleTask(std::function<void()> task, std::chrono::milliseconds after);

private:
    struct Job {
        FrameRequest request;
        bool done = false;
        FrameResult result;
    };
    struct Client {
        uint64_t last_seq = 0;
        bool any = false;
        std::shared_ptr<Job> pending;  // not started
        uint64_t last_use = 0;
    };
    void run();
    bool evictIdleClient();
    std::shared_ptr<Job> nextJob();  // under mutex_: the next client's pending job, in turn

    std::mutex mutex_;
    std::condition_variable wake_, finished_;
    std::map<std::string, Client> clients_;
    std::string last_client_;
    uint64_t clock_ = 0;
    bool stopping_ = false;
    std::function<void()> idle_task_;
    std::chrono::milliseconds idle_after_{0};
    bool idle_armed_ = false;  // a frame was rendered since the idle task last ran
    std::thread worker_;
};

}  // namespace viewer
}  // namespace isoplane
