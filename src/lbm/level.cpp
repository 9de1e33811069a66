#include "winglbm/lbm/level.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "winglbm/lbm/stream_collide_aa.hpp"

namespace winglbm {

namespace {

Index3 box_size(const Decomposition& d) { return {d.box.size(0), d.box.size(1), d.box.size(2)}; }

// The owned rows whose nodes feed the halo's messages: in the push, the rows that stream into
// a ghost slab sent to another rank; in the pull, the rows whose slots another rank's ghost
// slabs receive. Both are the planes z = 0 and nz - 1 facing a neighbour rank across that z
// side (in any direction with dz != 0), and the rows y = 0 and ny - 1 likewise for y; a
// neighbour rank across an x face (dy = dz = 0) needs a node of every row. What is left, the
// interior rows, can be swept while the messages fly: none of their nodes writes or reads a
// slot that the halo packs or unpacks.
// nullopt where every row feeds them, or none does (no neighbour rank) and no x self-copies
// are made behind the sweep (`x_self`: a periodic x with one rank along it, whose copies
// then follow the sweep row by row or plane by plane instead of a pass after it).
std::optional<RowBlock> interior_rows(const Decomposition& dec, const Index3& n, bool x_self) {
  bool side[3][2] = {};  // [axis][high side]: a neighbour rank across it
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int r = dec.neighbour[direction_index(dx, dy, dz)];
        if (r == MPI_PROC_NULL || r == dec.rank) continue;  // (0, 0, 0) is this rank
        const int axis = dz != 0 ? 2 : dy != 0 ? 1 : 0;
        side[axis][(axis == 2 ? dz : axis == 1 ? dy : dx) > 0] = true;
      }
  if (side[0][0] || side[0][1]) return std::nullopt;
  if (!side[1][0] && !side[1][1] && !side[2][0] && !side[2][1])
    return x_self ? std::optional<RowBlock>(RowBlock{0, n[1], 0, n[2]}) : std::nullopt;
  RowBlock in;
  in.y_lo = side[1][0] ? 1 : 0;
  in.y_hi = std::max(in.y_lo, side[1][1] ? n[1] - 1 : n[1]);
  in.z_lo = side[2][0] ? 1 : 0;
  in.z_hi = std::max(in.z_lo, side[2][1] ? n[2] - 1 : n[2]);
  return in;
}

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
void Level<T>::step(const std::function<void(int)>& after_plane, RowTap<T>* tap,
                    const RowEnds<T>* ends) {
  if (pair_open_) throw std::logic_error("Level::step between begin_pair and finish_pair");
  // The kinetic energy of the state at t, if asked for, row by row as the sweep comes to it.
  const bool measure = energy_requested_;
  if (measure) energy_.start(f_.interior(), std::move(energy_weights_));
  energy_requested_ = false;
  // The health check's rows likewise (lbm/row_health.hpp).
  const bool check = health_requested_;
  if (check) health_.start(f_.interior(), std::move(health_covers_));
  health_requested_ = false;
  const PopulationSlots at_t = slots_;
  const bool in_place = spec_.streaming == Streaming::aa;
  // In place, the kernel computes each row's moments from the populations it loads and hands
  // them over (lbm/row_moments.hpp); with two arrays each row is read just before the kernel.
  RowMoments* moments = nullptr;
  if (in_place && (measure || check)) {
    moments_.done = [&](int y, int z, const double* mass, const double* u2) {
      if (measure) energy_.finish_row(y, z, u2);
      if (check) health_.finish_row(y, z, mass, u2);
    };
    moments = &moments_;
  }
  auto before_row = [&](int y, int z) {
    if (moments) return;
    if (measure) energy_.measure_row(f_, at_t, y, z);
    if (check) health_.measure_row(f_, at_t, y, z);
  };
  if (in_place && after_plane) throw std::logic_error("in-place streaming has no after_plane hook");
  const bool even = parity_ == Parity::canonical;
  if (ends && !in_place) {  // the push sweep reads them from their slots
    ends->store_all(f_, slots_.at);
    ends = nullptr;
  }
  if (in_place && !even && tap) throw std::logic_error("a row tap in the odd in-place sweep");
  // In place, the even sweep's halo pulls the neighbours' post-collision values that the odd
  // sweep reads; the others push what left the box.
  const auto move =
      in_place && even ? PopulationHalo<T>::Move::pull : PopulationHalo<T>::Move::push;
  Field<T>& streamed = in_place ? f_ : f_next_;
  auto halo = [&](const std::function<void()>& part) { timed_halo(part); };
  const Index3 n = f_.interior();
  const std::optional<RowBlock> interior =
      overlap_ ? interior_rows(dec_, n, halo_.has_x_self()) : std::nullopt;
  std::visit(
      [&](const auto& collision) {
        RowBlock every_row = RowBlock::all(f_);
        every_row.hole = unswept_;
        if (!interior) {  // every row, then the exchange
          constexpr SweepKernel lines = SweepKernel::lines;
          if (in_place && even)  // eq. (A.8), the collision half
            collide_swap_rows(f_, collision, every_row, lines, before_row, tap, moments, ends);
          else if (in_place)  // eq. (A.8)
            stream_collide_in_place_rows(f_, collision, every_row, lines, before_row, moments,
                                         ends);
          else if (after_plane)  // eq. (A.8)
            stream_collide(f_, f_next_, collision, lines, after_plane, before_row, tap);
          else
            stream_collide(f_, f_next_, collision, lines, NoPlaneHook{}, before_row, tap);
          halo([&] { in_place&& even ? halo_.pull(f_) : halo_.exchange(streamed); });
          return;
        }
        // A periodic x with one rank along it: its copies made behind the sweep. Pulled
        // (the even in-place sweep), each row's right after the row, while it is in L1
        // (PopulationHalo::copy_x_row: the row before the one about to be swept, and the
        // last of each block after it; not timed apart, so in the sweep's phase); pushed,
        // plane by plane (copy_x_planes) up to plane `ready` - 1, once the planes on
        // either side are swept too.
        // In place, pushed (the odd sweep), likewise row by row: the values a row pushed out of
        // the x ends, right after it (PopulationHalo::copy_x_row).
        const bool x_planes = halo_.has_x_self();
        const bool pulled = move == PopulationHalo<T>::Move::pull;
        const bool x_rows = x_planes && (pulled || in_place);
        int pending_y = -1, pending_z = -1;  // the last row swept, its copies not made
        const auto copy_pending_row = [&] {
          if (pending_y >= 0) halo_.copy_x_row(f_, pending_y, pending_z);
          pending_y = -1;
        };
        auto before_row_copying = [&](int y, int z) {
          copy_pending_row();
          pending_y = y;
          pending_z = z;
          before_row(y, z);
        };
        // eq. (A.8) over a block of rows, in place the collision half (even) or all of it
        auto sweep = [&](RowBlock rows) {
          rows.hole = unswept_;
          if (x_rows && pulled) {  // the even in-place sweep
            collide_swap_rows(f_, collision, rows, SweepKernel::lines, before_row_copying, tap,
                              moments, ends);
            copy_pending_row();
          } else if (x_rows) {  // the odd in-place sweep
            stream_collide_in_place_rows(f_, collision, rows, SweepKernel::lines,
                                         before_row_copying, moments, ends);
            copy_pending_row();
          } else if (in_place && even)
            collide_swap_rows(f_, collision, rows, SweepKernel::lines, before_row, tap, moments,
                              ends);
          else if (in_place)
            stream_collide_in_place_rows(f_, collision, rows, SweepKernel::lines, before_row,
                                         moments, ends);
          else
            stream_collide_rows(f_, f_next_, collision, rows, SweepKernel::lines, before_row, tap);
        };
        // 1. The receives, then the rows that feed the messages (interior_rows): the planes
        //    below and above the interior's, and the rows beside it in each of its planes.
        halo([&] { halo_.begin(move); });
        if (x_planes) halo_.begin_copying_x_by_planes();
        int copied = 0;
        const auto copy_x_until = [&](int ready) {
          if (!x_planes || x_rows || ready <= copied) return;
          halo([&] { halo_.copy_x_planes(streamed, copied, ready); });
          copied = ready;
        };
        const int lag = move == PopulationHalo<T>::Move::push ? 1 : 0;
        sweep({0, n[1], 0, interior->z_lo});
        sweep({0, interior->y_lo, interior->z_lo, interior->z_hi});
        sweep({interior->y_hi, n[1], interior->z_lo, interior->z_hi});
        sweep({0, n[1], interior->z_hi, n[2]});
        complete_sweep_stores();
        // 2. The sends; then the interior rows while the messages fly, letting MPI progress
        //    them every few planes. after_plane(z) once every plane <= z has been read.
        halo([&] { halo_.send(streamed); });
        const auto plane_read = [&](int z) {
          if (after_plane) after_plane(z);
        };
        for (int z = 0; z < interior->z_lo; ++z) plane_read(z);
        constexpr int planes_per_test = 4;
        for (int z = interior->z_lo; z < interior->z_hi; ++z) {
          sweep({interior->y_lo, interior->y_hi, z, z + 1});
          copy_x_until(z + 1 - lag);
          plane_read(z);
          if ((z - interior->z_lo) % planes_per_test == planes_per_test - 1)
            halo([&] { halo_.test(); });
        }
        complete_sweep_stores();
        copy_x_until(n[2]);
        for (int z = interior->z_hi; z < n[2]; ++z) plane_read(z);
        // 3. Wait, and unpack what came.
        halo([&] { halo_.finish(streamed); });
      },
      collision_);
  if (in_place)
    set_parity(even ? Parity::swapped : Parity::canonical);
  else
    f_.swap(f_next_);
  walls_.apply(f_, parity_);  // eq. (A.19) and the slip-cancelling force
  add_body_force();           // eq. (A.9)
  if (measure) swept_energy_ = energy_.total();
  moments_.done = nullptr;
}

template <class T>
void Level<T>::replace_populations(const std::function<void(const Field<T>&, Field<T>&)>& build) {
  if (parity_ != Parity::canonical)
    throw std::logic_error("replace_populations needs the canonical storage");
  // In place, the moved populations are built in a second array allocated at the first shift
  // and kept: a free-flight run shifts its block tens of times per period, and a fresh array
  // would pay its page faults (the fine level's whole size) on every shift. check counts it
  // (plan.cpp) for a block that follows the body.
  if (spec_.streaming == Streaming::aa && f_next_.bytes() == 0)
    f_next_ = Field<T>(d3q15::Q, box_size(dec_));
  build(f_, f_next_);
  f_.swap(f_next_);
}

template <class T>
void Level<T>::add_body_force() {
  const Index3 n = f_.interior();
  add_body_force_rows(slots_, 0, n[1], 0, n[2]);
}

template <class T>
void Level<T>::add_body_force_rows(const PopulationSlots& at, int y_lo, int y_hi, int z_lo,
                                   int z_hi) {
  const auto& g = spec_.body_force;
  if (g[0] == 0 && g[1] == 0 && g[2] == 0) return;
  const Box& b = walls_.fluid_box();
  for (int i = 0; i < d3q15::Q; ++i) {
    const T df =
        T(3.0 * d3q15::E[i] * (d3q15::cx[i] * g[0] + d3q15::cy[i] * g[1] + d3q15::cz[i] * g[2]));
    if (df == T(0)) continue;
    T* fi = f_.component(0) + at.at[i];
    for (int z = std::max(z_lo, b.lo[2]); z < std::min(z_hi, b.hi[2]); ++z)
      for (int y = std::max(y_lo, b.lo[1]); y < std::min(y_hi, b.hi[1]); ++y) {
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
double Level<T>::local_kinetic_energy(const RowWeights& weights) const {
  RowEnergy e;
  e.start(f_.interior(), weights);
  e.measure_all(f_, slots_);
  return e.total();
}

template <class T>
double Level<T>::kinetic_energy() const {
  const double e = local_kinetic_energy();
  double total = 0;
  MPI_Allreduce(&e, &total, 1, MPI_DOUBLE, MPI_SUM, dec_.comm);
  return total;
}

template class Level<double>;
template class Level<float>;

}  // namespace winglbm
