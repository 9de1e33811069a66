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

template <class T>
void pack(const Field<T>& f, const std::vector<std::int64_t>& offsets, T* out) {
  constexpr int Q = d3q15::Q;
  const std::int64_t stride = f.stride();
  const T* base = f.component(0);
  for (std::size_t k = 0; k < offsets.size(); ++k)
    for (int i = 0; i < Q; ++i) out[k * Q + i] = base[i * stride + offsets[k]];
}

}  // namespace

template <class T>
PopulationTransfer<T>::PopulationTransfer(MPI_Comm comm, int tag,
                                          std::vector<std::vector<std::int64_t>> send_offsets,
                                          const std::vector<std::int64_t>& recv_nodes)
    : comm_(comm), tag_(tag), send_offsets_(std::move(send_offsets)) {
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
  recv_.assign(std::size_t(total) * d3q15::Q, T(0));
  send_buf_.resize(size);
  for (int r = 0; r < size; ++r)
    if (r != rank_) send_buf_[r].resize(send_offsets_[r].size() * d3q15::Q);
  requests_.resize(2 * size);
}

template <class T>
void PopulationTransfer<T>::post(const Field<T>& f) {
  constexpr int Q = d3q15::Q;
  const int size = int(recv_count_.size());
  const MPI_Datatype type = mpi_type<T>();
  pending_ = 0;
  for (int r = 0; r < size; ++r)
    if (r != rank_ && recv_count_[r] > 0)
      MPI_Irecv(recv_.data() + recv_first_[r] * Q, int(recv_count_[r] * Q), type, r, tag_, comm_,
                &requests_[pending_++]);
  for (int r = 0; r < size; ++r) {
    if (send_offsets_[r].empty()) continue;
    if (r == rank_) {
      pack(f, send_offsets_[r], recv_.data() + recv_first_[r] * Q);
      continue;
    }
    pack(f, send_offsets_[r], send_buf_[r].data());
    MPI_Isend(send_buf_[r].data(), int(send_buf_[r].size()), type, r, tag_, comm_,
              &requests_[pending_++]);
  }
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
