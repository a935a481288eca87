// SPDX-License-Identifier: BSD-3-Clause
// The tile compositor's collectives (exchange.h) over an MPI communicator, one MPI call each:
// the only unit of the compositing that calls MPI, built only where MPI is found.
#pragma once

#include <mpi.h>

#include "render/distributed/exchange.h"

namespace isoplane {

class MpiExchange final : public PartExchange {
public:
    // comm must outlive the exchange. MPI's failures abort the job (MPI_ERRORS_ARE_FATAL).
    explicit MpiExchange(MPI_Comm comm);
    int rank() const override { return rank_; }
    int size() const override { return size_; }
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
    MPI_Comm comm_;
    int rank_ = 0, size_ = 1;
};

}  // namespace isoplane
