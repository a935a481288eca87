// SPDX-License-Identifier: BSD-3-Clause
// The compositor's collectives on MPI (mpi_exchange.h). Counts are ints here: the compositor
// checks every count against INT_MAX before it asks.
#include "render/distributed/mpi_exchange.h"

namespace isoplane {

MpiExchange::MpiExchange(MPI_Comm comm) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
}

void MpiExchange::allGather(const uint64_t* mine, size_t words, uint64_t* all) {
    MPI_Allgather(mine, int(words), MPI_UINT64_T, all, int(words), MPI_UINT64_T, comm_);
}

bool MpiExchange::everywhere(bool mine) {
    int fits = mine, all = 0;
    MPI_Allreduce(&fits, &all, 1, MPI_INT, MPI_MIN, comm_);
    return all != 0;
}

void MpiExchange::allToAllCounts(const uint64_t* sent, uint64_t* received) {
    MPI_Alltoall(sent, 1, MPI_UINT64_T, received, 1, MPI_UINT64_T, comm_);
}

void MpiExchange::allToAllEvents(const PixelEvent* send, const int* send_count, const int* send_first,
                                 PixelEvent* recv, const int* recv_count, const int* recv_first) {
    MPI_Datatype event_type;
    MPI_Type_contiguous(int(sizeof(PixelEvent)), MPI_BYTE, &event_type);
    MPI_Type_commit(&event_type);
    MPI_Alltoallv(send, send_count, send_first, event_type, recv, recv_count, recv_first, event_type, comm_);
    MPI_Type_free(&event_type);
}

void MpiExchange::unite(uint64_t* words, size_t count) {
    MPI_Allreduce(MPI_IN_PLACE, words, int(count), MPI_UINT64_T, MPI_BOR, comm_);
}

double MpiExchange::minimum(double mine) {
    MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_DOUBLE, MPI_MIN, comm_);
    return mine;
}

uint64_t MpiExchange::sumAt(uint64_t mine, int root) {
    uint64_t sum = mine;
    MPI_Reduce(rank_ == root ? MPI_IN_PLACE : &mine, &sum, 1, MPI_UINT64_T, MPI_SUM, root, comm_);
    return rank_ == root ? sum : 0;
}

namespace {

// Bytes at base + unit * piece.first, unit * piece.count long, for each piece: where the root
// receives a process's packed pixels.
MPI_Datatype placesOf(const std::vector<PixelPiece>& pieces, size_t unit) {
    std::vector<int> lengths(pieces.size());
    std::vector<MPI_Aint> places(pieces.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
        lengths[i] = int(unit * pieces[i].count);  // within the process's count, checked
        places[i] = MPI_Aint(unit * pieces[i].first);
    }
    MPI_Datatype type;
    MPI_Type_create_hindexed(int(pieces.size()), lengths.data(), places.data(), MPI_BYTE, &type);
    MPI_Type_commit(&type);
    return type;
}

}  // namespace

void MpiExchange::transfer(const std::vector<PixelTransfer>& transfers) {
    std::vector<MPI_Request> requests(transfers.size());
    std::vector<MPI_Datatype> types;
    for (size_t i = 0; i < transfers.size(); ++i) {
        const PixelTransfer& t = transfers[i];
        if (t.pieces) {
            types.push_back(placesOf(*t.pieces, t.unit));
            MPI_Irecv(t.data, 1, types.back(), t.peer, t.tag, comm_, &requests[i]);
        } else {
            MPI_Isend(t.data, int(t.bytes), MPI_BYTE, t.peer, t.tag, comm_, &requests[i]);
        }
    }
    MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    for (MPI_Datatype& t : types) MPI_Type_free(&t);
}

}  // namespace isoplane
