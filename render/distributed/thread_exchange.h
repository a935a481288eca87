// SPDX-License-Identifier: BSD-3-Clause
// The compositor's collectives (exchange.h) between N parts run on N threads of one process:
// the distributed compositing without MPI, for its tests and for one machine. Each collective is
// two meetings of all parts: each part shows its buffers, then each takes from the others what it
// needs. The parts' contributions are taken in an order the group shuffles per collective (from
// its seed), so that a result that depended on the order in which messages arrive would differ
// between seeds.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <vector>

#include "render/distributed/exchange.h"

namespace isoplane {

class ThreadExchangeGroup;

class ThreadExchange final : public PartExchange {
public:
    ThreadExchange(ThreadExchangeGroup& group, int rank) : group_(group), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override;
    void allGather(const uint64_t* mine, size_t words, uint64_t* all) override;
    bool everywhere(bool mine) override;
    void allToAllCounts(const uint64_t* sent, uint64_t* received) override;
    void allToAllEvents(const PixelEvent* send, const int* send_count, const int* send_first, PixelEvent* recv,
                        const int* recv_count, const int* recv_first) override;
    void unite(uint64_t* words, size_t count) override;
    double minimum(double mine) override;
    uint64_t sumAt(uint64_t mine, int root) override;
    void transfer(const std::vector<PixelTransfer>& transfers) override;

private:
    ThreadExchangeGroup& group_;
    int rank_;
};

// What each part shows the others in one collective.
struct PartShown {
    const void* data = nullptr;
    const int* counts = nullptr;
    const int* firsts = nullptr;
    double value = 0;
    uint64_t count = 0;
    const std::vector<PixelTransfer>* transfers = nullptr;
};

class ThreadExchangeGroup {
public:
    // parts >= 1. seed 0 takes contributions in rank order; any other seed in shuffled orders.
    explicit ThreadExchangeGroup(int parts, uint64_t seed = 0);
    int parts() const { return int(shown_.size()); }
    // Runs body(exchange) for every part on a thread of its own and waits for all. When a body
    // throws, the others are released from their meetings (they throw too) and the first
    // exception is rethrown here.
    void run(const std::function<void(PartExchange&)>& body);

private:
    friend class ThreadExchange;
    // Blocks until every part has arrived; throws once a part has failed.
    void meet();
    // The order in which a collective takes the parts' contributions: the same on every part.
    std::vector<int> arrivalOrder();

    std::vector<PartShown> shown_;
    std::mutex mutex_;
    std::condition_variable cv_;
    int arrived_ = 0;
    uint64_t generation_ = 0, seed_;
    bool failed_ = false;
    std::vector<int> arrival_;  // of the current collective, drawn by its first meeting's last part
};

}  // namespace isoplane
