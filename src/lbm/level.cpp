#include "winglbm/lbm/level.hpp"

#include <stdexcept>

#include "winglbm/lbm/stream_collide_aa.hpp"

namespace winglbm {

namespace {
Index3 box_size(const Decomposition& d) { return {d.box.size(0), d.box.size(1), d.box.size(2)}; }
}  // namespace

template <class T>
Level<T>::Level(MPI_Comm comm, const LevelSpec& spec)
    : spec_(spec),
      dec_(comm, spec.nodes, spec.periodic, spec.rank_grid),
      f_(d3q15::Q, box_size(dec_)),
      f_next_(spec.streaming == Streaming::two_array ? Field<T>(d3q15::Q, box_size(dec_))
                                                     : Field<T>()),
      halo_(dec_, f_),
      walls_(dec_, f_, spec.wall_faces()),
      collision_(make_collision<T>(spec.collision, spec.tau)) {
  set_parity(Parity::canonical);
}

template <class T>
void Level<T>::step(const std::function<void(int)>& after_plane) {
  if (spec_.streaming == Streaming::aa) {
    if (after_plane) throw std::logic_error("in-place streaming has no after_plane hook");
    const bool even = parity_ == Parity::canonical;
    std::visit(
        [&](const auto& collision) {
          if (even)
            collide_swap(f_, collision);  // eq. (A.8), the collision half
          else
            stream_collide_in_place(f_, collision);  // eq. (A.8)
        },
        collision_);
    set_parity(even ? Parity::swapped : Parity::canonical);
    const double t0 = halo_timer_ ? MPI_Wtime() : 0;
    if (even)
      halo_.pull(f_);  // the neighbours' post-collision values the odd sweep reads
    else
      halo_.exchange(f_);
    if (halo_timer_) *halo_timer_ += MPI_Wtime() - t0;
  } else {
    std::visit(
        [&](const auto& collision) {
          if (after_plane)
            stream_collide(f_, f_next_, collision, SweepKernel::lines, after_plane);  // eq. (A.8)
          else
            stream_collide(f_, f_next_, collision);
        },
        collision_);
    const double t0 = halo_timer_ ? MPI_Wtime() : 0;
    halo_.exchange(f_next_);
    if (halo_timer_) *halo_timer_ += MPI_Wtime() - t0;
    f_.swap(f_next_);
  }
  walls_.apply(f_, parity_);  // eq. (A.19) and the slip-cancelling force
  add_body_force();           // eq. (A.9)
}

template <class T>
void Level<T>::replace_populations(const std::function<void(const Field<T>&, Field<T>&)>& build) {
  if (parity_ != Parity::canonical)
    throw std::logic_error("replace_populations needs the canonical storage");
  if (spec_.streaming == Streaming::two_array) {
    build(f_, f_next_);
    f_.swap(f_next_);
    return;
  }
  Field<T> next(d3q15::Q, box_size(dec_));
  build(f_, next);
  f_.swap(next);
}

template <class T>
void Level<T>::add_body_force() {
  const auto& g = spec_.body_force;
  if (g[0] == 0 && g[1] == 0 && g[2] == 0) return;
  const Box& b = walls_.fluid_box();
  for (int i = 0; i < d3q15::Q; ++i) {
    const T df =
        T(3.0 * d3q15::E[i] * (d3q15::cx[i] * g[0] + d3q15::cy[i] * g[1] + d3q15::cz[i] * g[2]));
    if (df == T(0)) continue;
    T* fi = f_.component(0) + slots_.at[i];
    for (int z = b.lo[2]; z < b.hi[2]; ++z)
      for (int y = b.lo[1]; y < b.hi[1]; ++y) {
        T* row = fi + f_.index(0, y, z);
        for (int x = b.lo[0]; x < b.hi[0]; ++x) row[x] += df;
      }
  }
}

template <class T>
void Level<T>::set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) {
  const Index3 n = f_.interior();
  for_each_node(Box{{0, 0, 0}, n}, [&](int x, int y, int z) {
    const d3q15::Moments m = state(dec_.box.lo[0] + x, dec_.box.lo[1] + y, dec_.box.lo[2] + z);
    for (int i = 0; i < d3q15::Q; ++i)
      population(i, x, y, z) = d3q15::equilibrium<double>(i, m.p, m.ux, m.uy, m.uz);
  });
}

template <class T>
d3q15::Moments Level<T>::moments_at(int x, int y, int z) const {
  T fi[d3q15::Q];
  for (int i = 0; i < d3q15::Q; ++i) fi[i] = population(i, x, y, z);
  return d3q15::moments(fi);
}

template <class T>
double Level<T>::kinetic_energy() const {
  double e = 0;
  for_each_node(Box{{0, 0, 0}, f_.interior()}, [&](int x, int y, int z) {
    const d3q15::Moments m = moments_at(x, y, z);
    e += 0.5 * (m.ux * m.ux + m.uy * m.uy + m.uz * m.uz);
  });
  double total = 0;
  MPI_Allreduce(&e, &total, 1, MPI_DOUBLE, MPI_SUM, dec_.comm);
  return total;
}

template class Level<double>;
template class Level<float>;

}  // namespace winglbm
