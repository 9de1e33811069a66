// Moves all 15 populations of listed nodes of one field to other ranks, with non-blocking
// messages: the per-step half of a plan built with exchange_wanted (index_exchange.hpp). The
// grid interface uses one for coarse -> fine and one for fine -> coarse. A rank's message to
// itself is a direct copy. Received nodes are stored node-major (15 values per node), in
// rank order of the senders and, within one sender, in the order the receiver asked for them.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"

namespace winglbm {

template <class T>
class PopulationTransfer {
 public:
  PopulationTransfer() = default;
  // send_offsets[r]: Field offsets of this rank's nodes whose populations go to rank r;
  // recv_nodes[r]: how many nodes rank r sends here. `tag` keeps plans on one communicator
  // apart.
  PopulationTransfer(MPI_Comm comm, int tag, std::vector<std::vector<std::int64_t>> send_offsets,
                     const std::vector<std::int64_t>& recv_nodes);

  // Posts the receives, packs and sends (a self message is copied at once).
  void post(const Field<T>& f);
  // Waits for everything posted; then received() holds the values.
  void wait();

  const std::vector<T>& received() const { return recv_; }
  std::int64_t first_node_from(int rank) const { return recv_first_[rank]; }
  std::int64_t received_nodes() const { return std::int64_t(recv_.size()) / 15; }
  std::size_t bytes_sent_per_transfer() const;  // to other ranks
  std::size_t bytes() const;                    // buffers held

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int tag_ = 0, rank_ = 0;
  std::vector<std::vector<std::int64_t>> send_offsets_;
  std::vector<std::int64_t> recv_first_, recv_count_;
  std::vector<std::vector<T>> send_buf_;
  std::vector<T> recv_;
  std::vector<MPI_Request> requests_;
  int pending_ = 0;
};

}  // namespace winglbm
