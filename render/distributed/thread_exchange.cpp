// SPDX-License-Identifier: BSD-3-Clause
// Collectives between threads (thread_exchange.h).
#include "render/distributed/thread_exchange.h"

#include <algorithm>
#include <cstring>
#include <random>
#include <thread>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

// What a part meets once another part has failed: the others stop instead of waiting for it.
struct PartAbandoned : Error {
    PartAbandoned() : Error("thread exchange: another part failed") {}
};

}  // namespace

ThreadExchangeGroup::ThreadExchangeGroup(int parts, uint64_t seed) : shown_(size_t(std::max(parts, 1))), seed_(seed) {
    arrival_.resize(shown_.size());
    for (size_t k = 0; k < arrival_.size(); ++k) arrival_[k] = int(k);
}

void ThreadExchangeGroup::meet() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (failed_) throw PartAbandoned();
    const uint64_t generation = generation_;
    if (++arrived_ == parts()) {
        arrived_ = 0;
        ++generation_;
        if (seed_ != 0) {
            std::mt19937_64 rng(seed_ + generation_);
            std::shuffle(arrival_.begin(), arrival_.end(), rng);
        }
        cv_.notify_all();
        return;
    }
    cv_.wait(lock, [&] { return generation_ != generation || failed_; });
    if (generation_ == generation) throw PartAbandoned();
}

std::vector<int> ThreadExchangeGroup::arrivalOrder() { return arrival_; }

void ThreadExchangeGroup::run(const std::function<void(PartExchange&)>& body) {
    std::vector<std::exception_ptr> errors(shown_.size());
    std::vector<std::thread> threads;
    for (int k = 0; k < parts(); ++k)
        threads.emplace_back([this, k, &body, &errors] {
            try {
                ThreadExchange ex(*this, k);
                body(ex);
            } catch (...) {
                errors[size_t(k)] = std::current_exception();
                std::lock_guard<std::mutex> lock(mutex_);
                failed_ = true;
                cv_.notify_all();
            }
        });
    for (std::thread& t : threads) t.join();
    // The first part that failed on its own, before the others stopped for it.
    for (const std::exception_ptr& e : errors)
        if (e) {
            try {
                std::rethrow_exception(e);
            } catch (const PartAbandoned&) {
                continue;
            }
        }
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

int ThreadExchange::size() const { return group_.parts(); }

void ThreadExchange::allGather(const uint64_t* mine, size_t words, uint64_t* all) {
    group_.shown_[size_t(rank_)].data = mine;
    group_.meet();
    for (int k : group_.arrivalOrder())
        std::memcpy(all + size_t(k) * words, group_.shown_[size_t(k)].data, words * sizeof(uint64_t));
    group_.meet();
}

bool ThreadExchange::everywhere(bool mine) {
    group_.shown_[size_t(rank_)].count = mine;
    group_.meet();
    bool all = true;
    for (const PartShown& s : group_.shown_) all = all && s.count != 0;
    group_.meet();
    return all;
}

void ThreadExchange::allToAllCounts(const uint64_t* sent, uint64_t* received) {
    group_.shown_[size_t(rank_)].data = sent;
    group_.meet();
    for (int k : group_.arrivalOrder())
        received[k] = static_cast<const uint64_t*>(group_.shown_[size_t(k)].data)[rank_];
    group_.meet();
}

void ThreadExchange::allToAllEvents(const PixelEvent* send, const int* send_count, const int* send_first,
                                    PixelEvent* recv, const int* recv_count, const int* recv_first) {
    PartShown& me = group_.shown_[size_t(rank_)];
    me.data = send, me.counts = send_count, me.firsts = send_first;
    group_.meet();
    for (int k : group_.arrivalOrder()) {
        const PartShown& from = group_.shown_[size_t(k)];
        if (from.counts[rank_] != recv_count[k]) throw Error("thread exchange: the counts of the changes disagree");
        std::memcpy(recv + recv_first[k], static_cast<const PixelEvent*>(from.data) + from.firsts[rank_],
                    size_t(recv_count[k]) * sizeof(PixelEvent));
    }
    group_.meet();
}

void ThreadExchange::unite(uint64_t* words, size_t count) {
    const std::vector<uint64_t> mine(words, words + count);
    group_.shown_[size_t(rank_)].data = mine.data();
    group_.meet();
    for (int k : group_.arrivalOrder()) {
        const uint64_t* other = static_cast<const uint64_t*>(group_.shown_[size_t(k)].data);
        for (size_t i = 0; i < count; ++i) words[i] |= other[i];
    }
    group_.meet();
}

double ThreadExchange::minimum(double mine) {
    group_.shown_[size_t(rank_)].value = mine;
    group_.meet();
    double least = mine;
    for (const PartShown& s : group_.shown_) least = std::min(least, s.value);
    group_.meet();
    return least;
}

uint64_t ThreadExchange::sumAt(uint64_t mine, int root) {
    group_.shown_[size_t(rank_)].count = mine;
    group_.meet();
    uint64_t sum = 0;
    for (const PartShown& s : group_.shown_) sum += s.count;
    group_.meet();
    return rank_ == root ? sum : 0;
}

namespace {

// The send of part `from` to `to` with the tag; Error when it has none of that size.
const PixelTransfer& matchingSend(const std::vector<PixelTransfer>& sends, int to, const PixelTransfer& receive) {
    for (const PixelTransfer& s : sends)
        if (!s.pieces && s.peer == to && s.tag == receive.tag) {
            if (s.bytes != receive.bytes) throw Error("thread exchange: a transfer's sizes disagree");
            return s;
        }
    throw Error("thread exchange: a receive has no matching send");
}

}  // namespace

void ThreadExchange::transfer(const std::vector<PixelTransfer>& transfers) {
    group_.shown_[size_t(rank_)].transfers = &transfers;
    group_.meet();
    std::vector<const PixelTransfer*> receives;
    for (const PixelTransfer& t : transfers)
        if (t.pieces) receives.push_back(&t);
    const std::vector<int> arrival = group_.arrivalOrder();
    std::stable_sort(receives.begin(), receives.end(), [&](const PixelTransfer* a, const PixelTransfer* b) {
        return std::find(arrival.begin(), arrival.end(), a->peer) < std::find(arrival.begin(), arrival.end(), b->peer);
    });
    for (const PixelTransfer* r : receives) {
        const PixelTransfer& s = matchingSend(*group_.shown_[size_t(r->peer)].transfers, rank_, *r);
        size_t at = 0;
        for (const PixelPiece& piece : *r->pieces) {
            std::memcpy(r->data + r->unit * piece.first, s.data + at, r->unit * piece.count);
            at += r->unit * piece.count;
        }
    }
    group_.meet();
}

}  // namespace isoplane
