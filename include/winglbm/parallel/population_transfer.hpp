// Moves values of listed nodes of one field to other ranks, with non-blocking messages: the
// per-step half of a plan built with exchange_wanted (index_exchange.hpp). By default the
// values are a node's 15 populations; a packer may send any fixed number of values computed
// from them (the restriction sends the non-equilibrium stress). The grid interface uses such
// transfers for coarse -> fine and fine -> coarse. A rank's message to itself is a direct
// copy. Received nodes are stored node-major (values_per_node each), in rank order of the
// senders and, within one sender, in the order the receiver asked for them.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/grid/prefetch.hpp"
#include "winglbm/lattice/population_slots.hpp"

namespace winglbm {

template <class T>
class PopulationTransfer {
 public:
  PopulationTransfer() = default;
  // send_offsets[r]: Field offsets of this rank's nodes whose populations go to rank r;
  // recv_nodes[r]: how many nodes rank r sends here. `tag` keeps plans on one communicator
  // apart.
  PopulationTransfer(MPI_Comm comm, int tag, std::vector<std::vector<std::int64_t>> send_offsets,
                     const std::vector<std::int64_t>& recv_nodes, int values_per_node = 15);

  // Posts the receives, packs the 15 populations of each node and sends (a self message is
  // copied at once). f_i of the node at offset k is f.component(0)[slots.at[i] + k]
  // (lattice/population_slots.hpp: the level's parity); without slots, component i at k.
  void post(const Field<T>& f, const PopulationSlots& slots);
  void post(const Field<T>& f) { post(f, PopulationSlots::of(f, Parity::canonical)); }
  // The same in parts, so that packing can follow a sweep through the field: begin_parts()
  // posts the receives; pack_until(f, limit, pack) packs, for every destination, the nodes
  // at offsets below `limit` not packed yet (the offsets of each destination ascend, as
  // planned); finish_parts(f, pack) packs the rest and sends. pack(f, offsets, count, out)
  // writes values_per_node values for each of the `count` nodes at offsets[0 .. count), node
  // after node, so that it can work on several nodes at once (SIMD across nodes).
  void begin_parts();
  template <class Pack>
  void pack_until(const Field<T>& f, std::int64_t limit, Pack&& pack) {
    for (std::size_t r = 0; r < send_offsets_.size(); ++r) {
      const std::vector<std::int64_t>& offsets = send_offsets_[r];
      std::size_t& from = packed_[r];
      std::size_t to = from;
      while (to < offsets.size() && offsets[to] < limit) ++to;
      if (to == from) continue;
      T* out = packing_buffer(int(r));
      pack(f, offsets.data() + from, to - from, out + from * per_node_);
      from = to;
    }
  }
  template <class Pack>
  void finish_parts(const Field<T>& f, Pack&& pack) {
    pack_until(f, INT64_MAX, pack);
    for (std::size_t r = 0; r < send_offsets_.size(); ++r)
      if (!send_offsets_[r].empty() && int(r) != rank_) send(int(r));
  }
  // For a producer that writes the values itself, in any order, between begin_parts() and
  // finish_parts(): destination r's node k (send_offsets(r)[k]) takes values_per_node values
  // at packing_buffer(r) + k values_per_node. mark_packed(), at any time after begin_parts(),
  // says that the producer writes them all before finish_parts, which then only sends.
  const std::vector<std::int64_t>& send_offsets(int r) const { return send_offsets_[r]; }
  T* packing_buffer(int r) {
    return r == rank_ ? recv_.data() + recv_first_[r] * per_node_ : send_buf_[r].data();
  }
  void mark_packed() {
    for (std::size_t r = 0; r < send_offsets_.size(); ++r) packed_[r] = send_offsets_[r].size();
  }
  // The packer of post(f, slots): the 15 populations of each node, where `slots` puts them.
  static auto populations(const PopulationSlots& slots) {
    return [slots](const Field<T>& f, const std::int64_t* offsets, std::size_t count, T* out) {
      const T* data = f.component(0);
      for (std::size_t k = 0; k < count; ++k) {
        if (k + prefetch_ahead < count)
          prefetch_populations_read(data, slots, offsets[k + prefetch_ahead]);
        const T* base = data + offsets[k];
        for (int i = 0; i < 15; ++i) out[k * 15 + i] = base[slots.at[i]];
      }
    };
  }
  // Waits for everything posted; then received() holds the values.
  void wait();

  const std::vector<T>& received() const { return recv_; }
  std::int64_t first_node_from(int rank) const { return recv_first_[rank]; }
  std::int64_t received_nodes() const { return std::int64_t(recv_.size()) / per_node_; }
  int values_per_node() const { return per_node_; }
  std::size_t bytes_sent_per_transfer() const;  // to other ranks
  std::size_t bytes() const;                    // buffers held

 private:
  void begin();         // posts the receives; nothing packed yet
  void send(int rank);  // sends the packed buffer to `rank`

  MPI_Comm comm_ = MPI_COMM_NULL;
  int tag_ = 0, rank_ = 0, per_node_ = 15;
  std::vector<std::vector<std::int64_t>> send_offsets_;
  std::vector<std::int64_t> recv_first_, recv_count_;
  std::vector<std::vector<T>> send_buf_;
  std::vector<T> recv_;
  std::vector<MPI_Request> requests_;
  std::vector<std::size_t> packed_;  // per destination: nodes packed since begin()
  int pending_ = 0;
  bool ascending_ = true;  // every destination's offsets ascend (packing in parts)
};

}  // namespace winglbm
