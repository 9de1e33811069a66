#include "winglbm/parallel/index_exchange.hpp"

#include <stdexcept>

namespace winglbm {

std::vector<std::vector<std::int64_t>> exchange_wanted(
    MPI_Comm comm, const std::vector<std::vector<std::int64_t>>& wanted) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (int(wanted.size()) != size)
    throw std::invalid_argument("exchange_wanted: one list per rank is needed");
  std::vector<int> send_counts(size), recv_counts(size), send_displs(size), recv_displs(size);
  std::vector<std::int64_t> send;
  for (int r = 0; r < size; ++r) {
    send_counts[r] = int(wanted[r].size());
    send_displs[r] = int(send.size());
    send.insert(send.end(), wanted[r].begin(), wanted[r].end());
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    recv_displs[r] = total;
    total += recv_counts[r];
  }
  std::vector<std::int64_t> recv(total);
  MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_INT64_T, recv.data(),
                recv_counts.data(), recv_displs.data(), MPI_INT64_T, comm);
  std::vector<std::vector<std::int64_t>> asked(size);
  for (int r = 0; r < size; ++r)
    asked[r].assign(recv.begin() + recv_displs[r], recv.begin() + recv_displs[r] + recv_counts[r]);
  return asked;
}

}  // namespace winglbm
