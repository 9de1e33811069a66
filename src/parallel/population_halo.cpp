#include "winglbm/parallel/population_halo.hpp"

#include <algorithm>
#include <climits>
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
        link.x_self = to == dec.rank && from == dec.rank && dy == 0 && dz == 0;
        has_x_self_ = has_x_self_ || link.x_self;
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
void PopulationHalo<T>::move(Field<T>& f, Move move) {
  begin(move);
  send(f);
  finish(f);
}

// Push: ghost slabs `send` go to `to`, into its owned slabs `recv`. Pull: owned slabs `recv`
// go to `from`, into its ghost slabs `send`.
template <class T>
void PopulationHalo<T>::begin(Move move) {
  if (in_move_) throw std::logic_error("PopulationHalo::begin: the last move is not finished");
  in_move_ = true;
  move_ = move;
  x_by_planes_ = false;
  const bool pull = move == Move::pull;
  posted_ = 0;
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    const int source = pull ? l.to : l.from;
    const std::size_t count = pull ? l.send_count : l.recv_count;
    std::vector<T>& buf = pull ? send_buf_[k] : recv_buf_[k];
    if (count > 0 && source != rank_)
      MPI_Irecv(buf.data(), int(count), mpi_type<T>(), source, l.tag, comm_, &requests_[posted_++]);
  }
}

template <class T>
void PopulationHalo<T>::send(const Field<T>& f) {
  if (!in_move_) throw std::logic_error("PopulationHalo::send before begin");
  const bool pull = move_ == Move::pull;
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    const int dest = pull ? l.from : l.to;
    const std::size_t count = pull ? l.recv_count : l.send_count;
    if (count == 0 || dest == rank_) continue;
    std::vector<T>& buf = pull ? recv_buf_[k] : send_buf_[k];
    T* out = buf.data();
    for (const Slab& s : pull ? l.recv : l.send) {
      const T* src = f.component(s.population);
      for_each_node(s.box, [&](int x, int y, int z) { *out++ = src[f.index(x, y, z)]; });
    }
    MPI_Isend(buf.data(), int(count), mpi_type<T>(), dest, l.tag, comm_, &requests_[posted_++]);
  }
}

template <class T>
void PopulationHalo<T>::test() {
  int done = 0;
  if (posted_ > 0) MPI_Testall(posted_, requests_.data(), &done, MPI_STATUSES_IGNORE);
}

// A periodic axis with a single rank along it: this rank is its own neighbour, and a direct
// copy between the ghost layer and the owned nodes replaces the message: the slabs of `l`
// within planes [z_lo, z_hi).
template <class T>
void PopulationHalo<T>::copy_self(Field<T>& f, const Link& l, int z_lo, int z_hi) const {
  const bool pull = move_ == Move::pull;
  const std::vector<Slab>& packed = pull ? l.recv : l.send;
  const std::vector<Slab>& unpacked = pull ? l.send : l.recv;
  for (std::size_t s = 0; s < l.send.size(); ++s) {
    T* data = f.component(l.send[s].population);
    const Box& to = unpacked[s].box;
    Box from = packed[s].box;
    const std::int64_t shift =
        f.index(to.lo[0], to.lo[1], to.lo[2]) - f.index(from.lo[0], from.lo[1], from.lo[2]);
    from.lo[2] = std::max(from.lo[2], z_lo);
    from.hi[2] = std::min(from.hi[2], z_hi);
    for_each_node(from, [&](int x, int y, int z) {
      const std::int64_t k = f.index(x, y, z);
      data[k + shift] = data[k];
    });
  }
}

template <class T>
void PopulationHalo<T>::copy_x_planes(Field<T>& f, int z_lo, int z_hi) const {
  if (!in_move_ || !x_by_planes_)
    throw std::logic_error("PopulationHalo::copy_x_planes outside a move copying x by planes");
  for (const Link& l : links_)
    if (l.x_self) copy_self(f, l, z_lo, z_hi);
}

template <class T>
void PopulationHalo<T>::copy_x_row(Field<T>& f, int y, int z) const {
  if (!in_move_ || !x_by_planes_)
    throw std::logic_error("PopulationHalo::copy_x_row outside a move copying x by planes");
  copy_x_row(f, y, z, move_);
}

template <class T>
void PopulationHalo<T>::copy_x_row(Field<T>& f, int y, int z, Move move) const {
  const bool pull = move == Move::pull;
  for (const Link& l : links_) {
    if (!l.x_self) continue;
    // As copy_self, for the nodes of the slabs that row (y, z)'s sweep made. A pull: from the
    // owned slab (x = 0 or n - 1) to the ghost slab at the row's other end. A push: from the
    // ghost node (x = n or -1) of row (y + c_y, z + c_z) that this row pushed population i into
    // to the owned node at that row's other end, where the slab holds it (beyond the box in y or
    // z another link carries it).
    for (std::size_t s = 0; s < l.send.size(); ++s) {
      const int i = l.send[s].population;
      const Box& ghost = l.send[s].box;
      const Box& owned = l.recv[s].box;
      const int yy = pull ? y : y + d3q15::cy[i], zz = pull ? z : z + d3q15::cz[i];
      if (yy < ghost.lo[1] || yy >= ghost.hi[1] || zz < ghost.lo[2] || zz >= ghost.hi[2]) continue;
      T* data = f.component(i);
      const std::int64_t at_ghost = f.index(ghost.lo[0], yy, zz),
                         at_owned = f.index(owned.lo[0], yy, zz);
      if (pull)
        data[at_ghost] = data[at_owned];
      else
        data[at_owned] = data[at_ghost];
    }
  }
}

template <class T>
void PopulationHalo<T>::finish(Field<T>& f) {
  if (!in_move_) throw std::logic_error("PopulationHalo::finish before begin");
  const bool pull = move_ == Move::pull;
  auto unpacked = [&](const Link& l) -> const std::vector<Slab>& { return pull ? l.send : l.recv; };
  // The self copies come here, after every sweep, since a sweep's line kernel writes the
  // owned x-face slots it fills (those of x made by copy_x_planes when the sweep asked).
  for (const Link& l : links_)
    if (l.to == rank_ && l.from == rank_ && !(l.x_self && x_by_planes_))
      copy_self(f, l, INT_MIN, INT_MAX);
  MPI_Waitall(posted_, requests_.data(), MPI_STATUSES_IGNORE);
  posted_ = 0;
  in_move_ = false;
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const Link& l = links_[k];
    if ((pull ? l.to : l.from) == rank_) continue;
    const T* in = (pull ? send_buf_[k] : recv_buf_[k]).data();
    for (const Slab& s : unpacked(l)) {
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
