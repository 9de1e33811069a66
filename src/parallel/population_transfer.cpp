#include "winglbm/parallel/population_transfer.hpp"

#include <stdexcept>
#include <type_traits>
#include <utility>

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

namespace {

template <class T>
MPI_Datatype mpi_type() {
  return std::is_same_v<T, double> ? MPI_DOUBLE : MPI_FLOAT;
}

}  // namespace

template <class T>
PopulationTransfer<T>::PopulationTransfer(MPI_Comm comm, int tag,
                                          std::vector<std::vector<std::int64_t>> send_offsets,
                                          const std::vector<std::int64_t>& recv_nodes,
                                          int values_per_node)
    : comm_(comm), tag_(tag), per_node_(values_per_node), send_offsets_(std::move(send_offsets)) {
  int size = 1;
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size);
  if (int(send_offsets_.size()) != size || int(recv_nodes.size()) != size)
    throw std::invalid_argument("PopulationTransfer: one list per rank is needed");
  if (send_offsets_[rank_].size() != std::size_t(recv_nodes[rank_]))
    throw std::logic_error("PopulationTransfer: the self message does not match itself");
  recv_first_.resize(size);
  recv_count_ = recv_nodes;
  std::int64_t total = 0;
  for (int r = 0; r < size; ++r) {
    recv_first_[r] = total;
    total += recv_nodes[r];
  }
  recv_.assign(std::size_t(total) * per_node_, T(0));
  send_buf_.resize(size);
  for (int r = 0; r < size; ++r)
    if (r != rank_) send_buf_[r].resize(send_offsets_[r].size() * per_node_);
  requests_.resize(2 * size);
  for (const auto& offsets : send_offsets_)
    for (std::size_t k = 1; k < offsets.size(); ++k)
      if (offsets[k] <= offsets[k - 1]) ascending_ = false;
}

template <class T>
void PopulationTransfer<T>::begin() {
  pending_ = 0;
  packed_.assign(send_offsets_.size(), 0);
  for (std::size_t r = 0; r < recv_count_.size(); ++r)
    if (int(r) != rank_ && recv_count_[r] > 0)
      MPI_Irecv(recv_.data() + recv_first_[r] * per_node_, int(recv_count_[r] * per_node_),
                mpi_type<T>(), int(r), tag_, comm_, &requests_[pending_++]);
}

template <class T>
void PopulationTransfer<T>::begin_parts() {
  if (!ascending_)
    throw std::logic_error("PopulationTransfer: packing in parts needs ascending offsets");
  begin();
}

template <class T>
void PopulationTransfer<T>::send(int r) {
  MPI_Isend(send_buf_[r].data(), int(send_buf_[r].size()), mpi_type<T>(), r, tag_, comm_,
            &requests_[pending_++]);
}

template <class T>
void PopulationTransfer<T>::post(const Field<T>& f, const PopulationSlots& slots) {
  if (per_node_ != d3q15::Q)
    throw std::logic_error("PopulationTransfer: populations need 15 values per node");
  begin();  // all at once: any order of offsets will do
  finish_parts(f, populations(slots));
}

template <class T>
void PopulationTransfer<T>::wait() {
  MPI_Waitall(pending_, requests_.data(), MPI_STATUSES_IGNORE);
  pending_ = 0;
}

template <class T>
std::size_t PopulationTransfer<T>::bytes_sent_per_transfer() const {
  std::size_t n = 0;
  for (const auto& b : send_buf_) n += b.size() * sizeof(T);
  return n;
}

template <class T>
std::size_t PopulationTransfer<T>::bytes() const {
  std::size_t n = recv_.size() * sizeof(T) + bytes_sent_per_transfer();
  for (const auto& o : send_offsets_) n += o.size() * sizeof(std::int64_t);
  return n;
}

template class PopulationTransfer<double>;
template class PopulationTransfer<float>;

}  // namespace winglbm
