#include "winglbm/refinement/two_level_grid.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

#include "winglbm/lattice/units.hpp"

namespace winglbm {

namespace {

MPI_Comm duplicate(MPI_Comm comm) {
  MPI_Comm c = MPI_COMM_NULL;
  MPI_Comm_dup(comm, &c);
  return c;
}

}  // namespace

TwoLevelSpec make_two_level_spec(const BlockGeometry& block, double tau_fine,
                                 const std::array<double, 3>& body_force, int ranks,
                                 const Index3& requested, const CollisionSpec& collision) {
  TwoLevelSpec s;
  s.block = block;
  s.tau_fine = tau_fine;
  s.tau_coarse = tau_at_level(tau_fine, 2);
  s.coarse = coarse_level_shape(block);
  s.fine = fine_level_shape(block);
  s.coarse.tau = s.tau_coarse;
  s.fine.tau = tau_fine;
  s.coarse.collision = s.fine.collision = collision;
  for (int a = 0; a < 3; ++a) {
    s.fine.body_force[a] = body_force[a];
    s.coarse.body_force[a] = 2 * body_force[a];  // the velocity gained in two fine steps
  }
  s.coarse.rank_grid = choose_rank_grid(ranks, s.coarse.nodes, requested);
  s.fine.rank_grid = choose_rank_grid(ranks, s.fine.nodes, requested);
  return s;
}

template <class T>
TwoLevelGrid<T>::TwoLevelGrid(MPI_Comm comm, const TwoLevelSpec& spec)
    : spec_(spec), comm_(duplicate(comm)), coarse_(comm, spec.coarse), fine_(comm, spec.fine) {
  rebuild_interface();
}

template <class T>
TwoLevelGrid<T>::~TwoLevelGrid() {
  c2f_.reset();
  f2c_.reset();
  if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
}

template <class T>
Prolongation TwoLevelGrid<T>::prolongation() const {
  return Prolongation(spec_.fine.collision, spec_.tau_fine, spec_.tau_coarse);
}

template <class T>
void TwoLevelGrid<T>::store_held_ends() const {
  if (!held_ends_) return;
  // Logically const: the state is the same, only where its values lie changes.
  Level<T>& fine = const_cast<Level<T>&>(fine_);
  c2f_->x_ends().store_all(fine.populations(), fine.slots().at);
  held_ends_ = false;
}

template <class T>
void TwoLevelGrid<T>::rebuild_interface() {
  store_held_ends();  // from the plan about to be replaced
  const InterfaceLevels<T> levels{comm_,
                                  spec_.block,
                                  coarse_.decomposition(),
                                  fine_.decomposition(),
                                  coarse_.populations(),
                                  fine_.populations()};
  c2f_ = std::make_unique<CoarseToFine<T>>(levels, prolongation(), spec_.time_interpolation);
  f2c_ = std::make_unique<FineToCoarse<T>>(
      levels, Restriction(spec_.fine.collision, spec_.tau_fine, spec_.tau_coarse),
      spec_.restriction_filter);
  c2f_->prime(coarse_.populations(), coarse_.slots());
  leave_unread_coarse_nodes();
}

// The coarse nodes deep under the block: nothing reads their swept values. What they stream
// reaches only restricted nodes: the deep ones are read by nothing but each other (the
// interface stencils lie on the interface faces' coarse planes, outside the restricted nodes),
// and the border layer's states are replaced by the restriction at the start of the next step
// before the coarse sweep reads them; readers of the coarse level between steps get every
// restricted node restricted anew (coarse(), restrict_all). So the coarse sweeps leave them.
template <class T>
void TwoLevelGrid<T>::leave_unread_coarse_nodes() {
  Box local{};
  if (leave_unread_) {
    const Box& box = coarse_.decomposition().box;
    const Box global = spec_.block.unread_coarse_box(box);
    if (!global.empty())
      for (int a = 0; a < 3; ++a) {
        local.lo[a] = global.lo[a] - box.lo[a];
        local.hi[a] = global.hi[a] - box.lo[a];
      }
  }
  coarse_.leave_unswept(local);
}

// The refinement time step (DESIGN.md section 3), from coarse time t to t + 2 fine steps.
// The restriction of the state at t (DESIGN.md's step 3 of the previous coarse step) is done
// here, at the start of the next one: the same numbers, since nothing changes the levels in
// between (reading the coarse level restricts on demand, coarse()), but the fine nodes it needs are
// packed while the first fine sweep reads them, so their lines come from the cache, not from memory
// a second time (on the block's x-faces each node has its own line in every component).
// With in-place streaming (lattice/population_slots.hpp) the sweep overwrites the state at t
// as it reads it, so the restriction packs it all before the sweep; the fine level steps even
// then odd, so it is canonical between coarse steps; the coarse level's parity alternates
// from one coarse step to the next, and everything that reads or writes either level between
// steps goes through its slots().
template <class T>
void TwoLevelGrid<T>::step(const std::function<void(int)>& after_fine_substep) {
  double t0 = profile_ ? MPI_Wtime() : 0;
  auto lap = [&](TwoLevelProfile::Phase phase) {
    if (!profile_) return;
    const double t1 = MPI_Wtime();
    profile_->seconds[phase] += t1 - t0;
    t0 = t1;
  };
  using P = TwoLevelProfile;
  // 1. Fine step 1 (t -> t + 1): collide-stream, halo, walls, body force. As the sweep
  //    passes each plane of the state at t, the restriction packs that plane's nodes (in
  //    place: all of them before the sweep).
  if (fine_.parity() != Parity::canonical)
    throw std::logic_error("TwoLevelGrid::step: the fine level is not canonical");
  //    With an operator that has a row tap (BGK), the filter's f - f^eq is the sweep's own
  //    (the same moments), added to the partial sums row by row as it relaxes them, and the
  //    twins' populations are those it loaded: nothing is packed.
  const Field<T>& state = fine_.populations();  // the state at t until the sweep ends
  const PopulationSlots at = fine_.slots();
  RowTap<T>* tap = fine_.collision_taps() ? f2c_->start_border_tapped() : nullptr;
  if (!tap) f2c_->start_border();
  //    In place, the interface layer's x-face nodes of the last fill 2 may still be held
  //    (held_ends_, step 7): the sweep relaxes them from registers. The packing reads none of
  //    the layer (the restricted nodes' stencils stay one node inside it).
  const RowEnds<T>* ends = held_ends_ ? &c2f_->x_ends() : nullptr;
  if (tap) {
    fine_.step({}, tap, ends);  // ends: only in place
  } else if (fine_.spec().streaming == Streaming::aa) {
    f2c_->pack_border_until(state, at, INT64_MAX);
    fine_.step({}, nullptr, ends);
  } else {
    const int planes = state.interior()[2];
    fine_.step([&](int z) {
      f2c_->pack_border_until(state, at, z + 1 < planes ? state.index(-1, -1, z + 1) : INT64_MAX);
    });
  }
  held_ends_ = false;
  lap(P::fine_step_1);
  // 2. Fine-to-coarse restriction at t of the coarse nodes under the block that stream out of
  //    it next (its border layer; the rest on demand, coarse()): exchange and filter.
  f2c_->finish_border(fine_.populations(), at, coarse_.populations(),
                      coarse_.slots());  // all packed already: reads nothing of the fine level
  lap(P::restrict_);
  // 3. Coarse level (t -> t + 2): collide-stream, equal-level (halo) communication, walls,
  //    body force. Asked to pair (pair_next_two_steps), from the canonical state, the coarse
  //    level's next step (t + 2 -> t + 4) is made here too on its rows away from the block,
  //    in the same pass (Level::begin_pair), and on the held rows at this point of the next
  //    step, once their border layer is restricted (Level::finish_pair).
  if (coarse_.pair_open())
    coarse_.finish_pair();
  else if (pair_requested_ && coarse_.can_step_pair())
    coarse_.begin_pair(held_coarse_rows());
  else
    coarse_.step();
  pair_requested_ = false;
  lap(P::coarse_step);
  // 4. Coarse-to-fine: the interface stencil populations at t + 2, interpolated in space.
  c2f_->post(coarse_.populations(), coarse_.slots());
  c2f_->complete();
  lap(P::post_complete);
  // 5. The interface layer of fine step 1, interpolated in time to t + 1 between the coarse
  //    data at t (kept since the last step, or priming) and t + 2; then the immersed boundary
  //    of fine step 1 (it forces the fine level only). In place, the layer's nodes on the x
  //    faces are handed to fine step 2 (CoarseToFine::x_ends, lbm/row_ends.hpp), which relaxes
  //    them from registers: each is alone in its 15 cache lines, which the fill would read and
  //    write only for the sweep to load them again. Nothing reads them in between: the
  //    immersed boundary's supports stay clear of the layer (MultiDirectForcing::
  //    supports_inside, checked by the run before every step).
  const bool hand = hand_x_ends_ && fine_.spec().streaming == Streaming::aa;
  c2f_->fill(fine_.populations(), fine_.slots(), 1, hand);
  lap(P::fill_1);
  in_callback_ = true;
  if (after_fine_substep) after_fine_substep(1);
  in_callback_ = false;
  // 6. Fine step 2 (to t + 2): the same, with the interface layer at t + 2.
  t0 = profile_ ? MPI_Wtime() : 0;
  fine_.step({}, nullptr, hand ? &c2f_->x_ends() : nullptr);
  lap(P::fine_step_2);
  // 7. Its layer likewise, the x-face nodes held for the next step's fine step 1
  //    (held_ends_) until then or until something reads the fine level (store_held_ends).
  c2f_->fill(fine_.populations(), fine_.slots(), 2, hand);
  held_ends_ = hand;
  lap(P::fill_2);
  in_callback_ = true;
  if (after_fine_substep) after_fine_substep(2);
  in_callback_ = false;
  c2f_->advance();
  coarse_stale_ = true;
  if (profile_) ++profile_->steps;
}

template <class T>
BlockShiftCounts TwoLevelGrid<T>::shift_block(const Index3& by) {
  const BlockGeometry from = spec_.block;
  Index3 lo;
  for (int a = 0; a < 3; ++a) lo[a] = from.origin[a] + by[a];
  // Unclipped extents: place_block clips a block that reaches a wall, which changes its shape
  // and is refused below.
  const BlockGeometry to = place_block(from.domain_cells, from.periodic, lo, from.extent);
  if (to.fine_nodes() != from.fine_nodes() || to.faces != from.faces)
    throw std::invalid_argument("fine block: shifted by (" + std::to_string(by[0]) + ", " +
                                std::to_string(by[1]) + ", " + std::to_string(by[2]) +
                                ") fine cells it would reach a wall");
  restrict_all();  // the coarse nodes the block uncovers get the fine solution
  BlockShiftCounts counts;
  fine_.replace_populations([&](const Field<T>& now, Field<T>& next) {
    counts =
        shift_fine_populations(comm_, from, to, coarse_.decomposition(), coarse_.populations(),
                               coarse_.slots(), fine_.decomposition(), now, next, prolongation());
  });
  spec_.block = to;
  rebuild_interface();
  coarse_stale_ = true;
  return counts;
}

template <class T>
void TwoLevelGrid<T>::restrict_all() {
  refuse_in_pair("restrict_all");
  store_held_ends();
  f2c_->restrict_to(fine_.populations(), fine_.slots(), coarse_.populations(), coarse_.slots());
  f2c_->restrict_interior(fine_.populations(), fine_.slots(), coarse_.populations(),
                          coarse_.slots());
  coarse_stale_ = false;
}

template <class T>
std::vector<char> TwoLevelGrid<T>::held_coarse_rows() const {
  // The coarse rows (y, z) of the block's coarse nodes, [lo, hi] on each axis, and `reach`
  // beyond: the interface stencils (up to 4 coarse nodes along a face's tangential axis, so
  // one node beyond the block) and the restricted border layer (inside it) lie there, with one
  // to spare. A row is swept whole (x along it), so rows, not nodes, are held.
  constexpr int reach = 2;
  const BlockGeometry& b = spec_.block;
  const Box& box = coarse_.decomposition().box;
  std::vector<char> near[2];  // [0: y, 1: z] per local index
  for (int k = 0; k < 2; ++k) {
    const int a = k + 1;
    const int lo = b.origin[a] / 2 - reach, hi = (b.origin[a] + b.extent[a]) / 2 + reach;
    const int nodes = b.coarse_nodes()[a];
    near[k].assign(std::size_t(box.size(a)), 0);
    for (int i = 0; i < box.size(a); ++i)
      for (int c = lo; c <= hi && !near[k][i]; ++c)
        near[k][i] = (b.periodic[a] ? ((c % nodes) + nodes) % nodes : c) == box.lo[a] + i;
  }
  const int ny = box.size(1), nz = box.size(2);
  std::vector<char> held(std::size_t(ny) * nz, 0);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) held[std::size_t(z) * ny + y] = near[0][y] && near[1][z];
  return held;
}

template <class T>
void TwoLevelGrid<T>::refuse_in_pair(const char* what) const {
  if (coarse_.pair_open())
    throw std::logic_error(std::string("TwoLevelGrid::") + what +
                           " between the two steps of a pair (the coarse level is half-stepped)");
}

template <class T>
const Level<T>& TwoLevelGrid<T>::coarse() {
  refuse_in_pair("coarse");
  if (coarse_stale_) restrict_all();
  return coarse_;
}

template <class T>
Level<T>& TwoLevelGrid<T>::coarse_for_update() {
  refuse_in_pair("coarse_for_update");
  if (coarse_stale_) restrict_all();
  coarse_stale_ = true;
  return coarse_;
}

template <class T>
Level<T>& TwoLevelGrid<T>::fine() {
  if (!in_callback_) store_held_ends();
  coarse_stale_ = true;
  return fine_;
}

template <class T>
const Level<T>& TwoLevelGrid<T>::fine() const {
  if (!in_callback_) store_held_ends();
  return fine_;
}

template <class T>
void TwoLevelGrid<T>::set_equilibrium(const std::function<d3q15::Moments(int, int, int)>& state) {
  refuse_in_pair("set_equilibrium");
  held_ends_ = false;  // every node is set anew
  const BlockGeometry& b = spec_.block;
  coarse_.set_equilibrium([&](int x, int y, int z) { return state(2 * x, 2 * y, 2 * z); });
  fine_.set_equilibrium([&](int x, int y, int z) {
    return state(b.fine_position(0, x), b.fine_position(1, y), b.fine_position(2, z));
  });
  c2f_->prime(coarse_.populations(), coarse_.slots());
  coarse_stale_ = true;
}

template <class T>
template <class Fn>
double TwoLevelGrid<T>::weighted_sum(Fn&& per_node) const {
  refuse_in_pair("a sum over the levels");
  store_held_ends();
  const BlockGeometry& b = spec_.block;
  double local = 0;
  for (const Level<T>* level : {&coarse_, &fine_}) {
    const bool is_coarse = level == &coarse_;
    const Box& box = level->decomposition().box;
    for_each_node(Box{{0, 0, 0}, level->populations().interior()}, [&](int x, int y, int z) {
      const Index3 g{box.lo[0] + x, box.lo[1] + y, box.lo[2] + z};
      const double w = is_coarse ? b.coarse_weight(g) : b.fine_weight(g);
      if (w != 0) local += w * per_node(level->moments_at(x, y, z));
    });
  }
  double total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return total;
}

template <class T>
double TwoLevelGrid<T>::mass() const {
  return weighted_sum([](const d3q15::Moments& m) { return m.p; });
}

template <class T>
RowWeights TwoLevelGrid<T>::coarse_weights() const {
  const BlockGeometry& b = spec_.block;
  const Box& box = coarse_.decomposition().box;
  std::array<std::vector<double>, 3> cell, inside;  // per axis, over this rank's nodes
  for (int a = 0; a < 3; ++a)
    for (int c = box.lo[a]; c < box.hi[a]; ++c) {
      cell[a].push_back(b.cell_factor(a, c));
      inside[a].push_back(b.inside_factor(a, c));
    }
  return [cell, inside](int y, int z, double* w) {
    const double cell_yz = cell[1][std::size_t(y)] * cell[2][std::size_t(z)];
    const double inside_yz = inside[1][std::size_t(y)] * inside[2][std::size_t(z)];
    for (std::size_t x = 0; x < cell[0].size(); ++x)
      w[x] = cell[0][x] * cell_yz - inside[0][x] * inside_yz;  // exact: halves and integers
  };
}

template <class T>
RowWeights TwoLevelGrid<T>::fine_weights() const {
  const BlockGeometry& b = spec_.block;
  const Box& box = fine_.decomposition().box;
  std::array<std::vector<double>, 3> factor;
  for (int a = 0; a < 3; ++a)
    for (int q = box.lo[a]; q < box.hi[a]; ++q) factor[a].push_back(b.fine_factor(a, q));
  return [factor](int y, int z, double* w) {
    const double yz = factor[1][std::size_t(y)] * factor[2][std::size_t(z)];
    for (std::size_t x = 0; x < factor[0].size(); ++x) w[x] = factor[0][x] * yz;
  };
}

// The coarse nodes of nonzero weight are never restricted ones (BlockGeometry::is_restricted),
// so this needs no restriction first, and a step's coarse sweep reads the same values.
template <class T>
double TwoLevelGrid<T>::kinetic_energy() const {
  refuse_in_pair("kinetic_energy");
  store_held_ends();
  double local =
      coarse_.local_kinetic_energy(coarse_weights()) + fine_.local_kinetic_energy(fine_weights());
  double total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return total;
}

template <class T>
void TwoLevelGrid<T>::measure_energy_in_next_step() {
  refuse_in_pair("measure_energy_in_next_step");
  coarse_.measure_energy_in_next_step(coarse_weights());
  fine_.measure_energy_in_next_step(fine_weights());  // taken by the first fine step
}

template <class T>
double TwoLevelGrid<T>::swept_energy() const {
  double local = coarse_.swept_energy() + fine_.swept_energy();
  double total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return total;
}

template <class T>
std::array<double, 3> TwoLevelGrid<T>::momentum() const {
  return {weighted_sum([](const d3q15::Moments& m) { return m.ux; }),
          weighted_sum([](const d3q15::Moments& m) { return m.uy; }),
          weighted_sum([](const d3q15::Moments& m) { return m.uz; })};
}

template <class T>
double TwoLevelGrid<T>::updates_per_step() const {
  return double(spec_.block.coarse_cells()) + 2.0 * double(spec_.block.fine_cells());
}

template <class T>
std::size_t TwoLevelGrid<T>::bytes() const {
  return coarse_.bytes() + fine_.bytes() + c2f_->bytes() + f2c_->bytes();
}

template <class T>
std::size_t TwoLevelGrid<T>::bytes_for(const TwoLevelSpec& spec, const Box& coarse,
                                       const Box& fine) {
  return Level<T>::bytes_for(spec.coarse, coarse) + Level<T>::bytes_for(spec.fine, fine) +
         CoarseToFine<T>::bytes_for(spec.block, fine) +
         FineToCoarse<T>::bytes_for(spec.block, coarse);
}

template class TwoLevelGrid<double>;
template class TwoLevelGrid<float>;

}  // namespace winglbm
