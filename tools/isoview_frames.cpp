// SPDX-License-Identifier: BSD-3-Clause
// isoview's frame worker (tools/isoview_frames.h).
#include "tools/isoview_frames.h"

#include <exception>

namespace isoplane {
namespace viewer {
namespace {

FrameResult message(int status, const std::string& text) {
    FrameResult r;
    r.status = status;
    r.body = text;
    return r;
}

}  // namespace

FrameWorker::FrameWorker() : worker_([this] { run(); }) {}

FrameWorker::~FrameWorker() { stop(); }

void FrameWorker::stop() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_ && !worker_.joinable()) return;
        stopping_ = true;
        for (auto& [id, client] : clients_) {
            if (!client.pending) continue;
            client.pending->result = message(503, "the server is stopping");
            client.pending->done = true;
            client.pending.reset();
        }
    }
    wake_.notify_all();
    finished_.notify_all();
    if (worker_.joinable()) worker_.join();
}

bool FrameWorker::evictIdleClient() {
    auto oldest = clients_.end();
    for (auto it = clients_.begin(); it != clients_.end(); ++it)
        if (!it->second.pending && (oldest == clients_.end() || it->second.last_use < oldest->second.last_use))
            oldest = it;
    if (oldest == clients_.end()) return false;
    clients_.erase(oldest);
    return true;
}

FrameResult FrameWorker::submit(FrameRequest request) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return message(503, "the server is stopping");
    if (!clients_.count(request.client) && clients_.size() >= kMaxClients && !evictIdleClient())
        return message(503, "too many clients at once");
    Client& client = clients_[request.client];
    client.last_use = ++clock_;
    if (client.any && request.seq <= client.last_seq)
        return message(409, "stale: seq " + std::to_string(request.seq) + " after " + std::to_string(client.last_seq));
    client.any = true;
    client.last_seq = request.seq;
    if (client.pending) {
        client.pending->result = message(409, "superseded by seq " + std::to_string(request.seq));
        client.pending->done = true;
    }
    auto job = std::make_shared<Job>();
    job->request = std::move(request);
    client.pending = job;
    wake_.notify_one();
    finished_.notify_all();
    finished_.wait(lock, [&] { return job->done; });
    return job->result;
}

std::shared_ptr<FrameWorker::Job> FrameWorker::nextJob() {
    auto it = clients_.upper_bound(last_client_);
    for (size_t k = 0; k < 2 * clients_.size(); ++k, ++it) {
        if (it == clients_.end()) it = clients_.begin();
        if (it == clients_.end()) break;
        if (it->second.pending) {
            last_client_ = it->first;
            std::shared_ptr<Job> job = std::move(it->second.pending);
            it->second.pending.reset();
            return job;
        }
    }
    return nullptr;
}

void FrameWorker::setIdleTask(std::function<void()> task, std::chrono::milliseconds after) {
    std::lock_guard<std::mutex> lock(mutex_);
    idle_task_ = std::move(task);
    idle_after_ = after;
}

void FrameWorker::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        std::shared_ptr<Job> job;
        const auto ready = [&] { return stopping_ || (job = nextJob()) != nullptr; };
        if (idle_armed_ && idle_task_) {
            if (!wake_.wait_for(lock, idle_after_, ready)) {
                idle_armed_ = false;
                const std::function<void()> task = idle_task_;
                lock.unlock();
                try {
                    task();
                } catch (const std::exception&) {
                    // The idle work only prepares later frames; their own render reports errors.
                }
                lock.lock();
                continue;
            }
        } else {
            wake_.wait(lock, ready);
        }
        if (stopping_ && !job) return;
        if (!job) continue;
        idle_armed_ = true;
        lock.unlock();
        FrameResult result;
        try {
            result = job->request.render();
        } catch (const std::exception& e) {
            result = message(500, e.what());
        }
        lock.lock();
        job->result = std::move(result);
        job->done = true;
        finished_.notify_all();
    }
}

}  // namespace viewer
}  // namespace isoplane
