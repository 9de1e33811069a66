#include "winglbm/parallel/population_halo.hpp"

#include <type_traits>
#include <utility>

#include "winglbm/lattice/d3q15.hpp"

namespace winglbm {

namespace {

template <class T>
MPI_Datatype mpi_type() {
  return std::is_same_v<T, double> ? MPI_DOUBLE : MPI_FLOAT;
}

// The ghost nodes beyond direction d that an owned node streamed population i into, for a
// box of n nodes: along an axis with d != 0 the ghost layer; along an axis with d == 0 the
// owned range shifted by c_i and clipped to it (the source x - c_i must be owned).
Box ghost_slab(const Index3& n, const Index3& d, int i) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      b.lo[a] = n[a];
      b.hi[a] = n[a] + 1;
    } else if (d[a] < 0) {
      b.lo[a] = -1;
      b.hi[a] = 0;
    } else {
      const int c = d3q15::c(i, a);
      b.lo[a] = c > 0 ? 1 : 0;
      b.hi[a] = c < 0 ? n[a] - 1 : n[a];
    }
  }
  return b;
}

// The owned nodes of the receiving rank that the sender's ghost slab in direction d maps to
// (the sender lies in direction -d from the receiver).
Box owned_slab(const Index3& n, const Index3& d, int i) {
  Box b = ghost_slab(n, d, i);
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) {
      b.lo[a] = 0;
      b.hi[a] = 1;
    } else if (d[a] < 0) {
      b.lo[a] = n[a] - 1;
      b.hi[a] = n[a];
    }
  }
  return b;
}

}  // namespace

template <class T>
PopulationHalo<T>::PopulationHalo(const Decomposition& dec, const Field<T>& layout)
    : comm_(dec.comm), rank_(dec.rank) {
  const Index3 n = layout.interior();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Index3 d{dx, dy, dz};
        const int to = dec.neighbour[direction_index(dx, dy, dz)];
        const int from = dec.neighbour[direction_index(-dx, -dy, -dz)];
        if (to == MPI_PROC_NULL && from == MPI_PROC_NULL) continue;
        Link link;
        link.to = to;
        link.from = from;
        link.tag = direction_index(dx, dy, dz);
        for (int i = 0; i < d3q15::Q; ++i) {
          bool crosses = true;
          for (int a = 0; a < 3; ++a)
            if (d[a] != 0 && d3q15::c(i, a) != d[a]) crosses = false;
          if (!crosses) continue;
          const Slab s{i, ghost_slab(n, d, i)};
          if (to != MPI_PROC_NULL && !s.box.empty()) {
            link.send.push_back(s);
            link.send_count += s.box.cells();
          }
          const Slab r{i, owned_slab(n, d, i)};
          if (from != MPI_PROC_NULL && !r.box.empty()) {
            link.recv.push_back(r);
            link.recv_count += r.box.cells();
          }
        }
        links_.push_back(std::move(link));
      }
  send_buf_.resize(links_.size());
  recv_buf_.resize(links_.size());
  for (std::size_t k = 0; k < links_.size(); ++k) {
    send_buf_[k].resize(links_[k].send_count);
    recv_buf_[k].resize(links_[k].recv_count);
  }
  requests_.resize(2 * links_.size());
}

template <class T>
void PopulationHalo<T>::exchange(Field<T>& f) {
  const MPI_Datatype type = mpi_type<T>();
  int nreq = 0;
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    if (l.recv_count > 0 && l.from != rank_)
      MPI_Irecv(recv_buf_[k].data(), int(l.recv_count), type, l.from, l.tag, comm_,
                &requests_[nreq++]);
  }
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    if (l.send_count == 0 || l.to == rank_) continue;
    T* out = send_buf_[k].data();
    for (const Slab& s : l.send) {
      const T* src = f.component(s.population);
      for_each_node(s.box, [&](int x, int y, int z) { *out++ = src[f.index(x, y, z)]; });
    }
    MPI_Isend(send_buf_[k].data(), int(l.send_count), type, l.to, l.tag, comm_, &requests_[nreq++]);
  }
  // A periodic axis with a single rank along it: this rank is its own neighbour, and a
  // direct copy from the ghost layer to the owned nodes replaces the message.
  for (const Link& l : links_) {
    if (l.to != rank_ || l.from != rank_) continue;
    for (std::size_t s = 0; s < l.send.size(); ++s) {
      T* data = f.component(l.send[s].population);
      const Box& from = l.send[s].box;
      const Box& to = l.recv[s].box;
      const std::int64_t shift =
          f.index(to.lo[0], to.lo[1], to.lo[2]) - f.index(from.lo[0], from.lo[1], from.lo[2]);
      for_each_node(from, [&](int x, int y, int z) {
        const std::int64_t k = f.index(x, y, z);
        data[k + shift] = data[k];
      });
    }
  }
  MPI_Waitall(nreq, requests_.data(), MPI_STATUSES_IGNORE);
  for (std::size_t k = 0; k < links_.size(); ++k) {
    if (links_[k].from == rank_) continue;
    const T* in = recv_buf_[k].data();
    for (const Slab& s : links_[k].recv) {
      T* dst = f.component(s.population);
      for_each_node(s.box, [&](int x, int y, int z) { dst[f.index(x, y, z)] = *in++; });
    }
  }
}

template <class T>
std::size_t PopulationHalo<T>::bytes_per_exchange() const {
  std::size_t n = 0;
  for (const Link& l : links_) n += l.send_count * sizeof(T);
  return n;
}

template class PopulationHalo<double>;
template class PopulationHalo<float>;

}  // namespace winglbm
