#include "winglbm/refinement/block_shift.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "winglbm/lattice/d3q15.hpp"
#include "winglbm/parallel/population_transfer.hpp"
#include "winglbm/refinement/interface_plan.hpp"

namespace winglbm {

namespace {

bool same_shape(const BlockGeometry& a, const BlockGeometry& b) {
  return a.fine_nodes() == b.fine_nodes() && a.faces == b.faces &&
         a.domain_cells == b.domain_cells && a.periodic == b.periodic;
}

}  // namespace

template <class T>
BlockShiftCounts shift_fine_populations(MPI_Comm comm, const BlockGeometry& from,
                                        const BlockGeometry& to, const Decomposition& coarse_dec,
                                        const Field<T>& coarse, const PopulationSlots& coarse_at,
                                        const Decomposition& fine_dec, const Field<T>& now,
                                        Field<T>& next, const Prolongation& prolongation) {
  if (!same_shape(from, to))
    throw std::invalid_argument("block shift: the shifted block must keep its shape");
  constexpr int Q = d3q15::Q;
  const Index3 nf = to.fine_nodes(), nc = to.coarse_nodes();
  const Box& box = fine_dec.box;
  BlockShiftCounts counts;

  // 1. Sort the owned nodes: kept here (copied at once), kept elsewhere (asked of the owner),
  //    or new (an interpolation stencil over coarse nodes, in an order fixed by the geometry
  //    alone, so that the sums do not depend on the decomposition).
  std::vector<std::int64_t> moved_from, moved_to;  // old global index, new local offset
  std::vector<StencilNode> stencil;                // node: global coarse index
  std::vector<std::int64_t> filled_to, first_entry{0};
  const std::int64_t stride_now = now.stride(), stride_next = next.stride();
  for_each_node(Box{{0, 0, 0}, next.interior()}, [&](int x, int y, int z) {
    const Index3 q{box.lo[0] + x, box.lo[1] + y, box.lo[2] + z};
    Index3 old{0, 0, 0}, pos{0, 0, 0};
    bool covered = true;
    for (int a = 0; a < 3; ++a) {
      pos[a] = to.fine_position(a, q[a]);
      old[a] = from.fine_index(a, pos[a]);
      covered = covered && old[a] >= 0;
    }
    const std::int64_t at = next.index(x, y, z);
    if (covered) {
      ++counts.kept;
      if (box.contains(old)) {
        const std::int64_t src =
            now.index(old[0] - box.lo[0], old[1] - box.lo[1], old[2] - box.lo[2]);
        for (int i = 0; i < Q; ++i)
          next.component(0)[i * stride_next + at] = now.component(0)[i * stride_now + src];
      } else {
        moved_from.push_back(linear_index(old, nf));
        moved_to.push_back(at);
      }
      return;
    }
    append_prolongation_stencil(to, pos, stencil);
    filled_to.push_back(at);
    first_entry.push_back(std::int64_t(stencil.size()));
  });
  counts.received = std::int64_t(moved_from.size());
  counts.filled = std::int64_t(filled_to.size());

  // 2. The kept nodes of other ranks: asked of their owners in the old block's numbering
  //    (same decomposition: the shape is unchanged), sent as they are.
  WantedPlan moved = plan_level_nodes(comm, moved_from, fine_dec, now, nf, "block shift");
  PopulationTransfer<T> move(comm, /*tag=*/401, std::move(moved.send_offsets), moved.recv_nodes());
  // 3. The coarse stencil nodes of the new nodes.
  std::vector<std::int64_t> needed;
  needed.reserve(stencil.size());
  for (const StencilNode& e : stencil) needed.push_back(e.node);
  WantedPlan fill = plan_level_nodes(comm, needed, coarse_dec, coarse, nc, "block shift fill");
  PopulationTransfer<T> fetch(comm, /*tag=*/402, std::move(fill.send_offsets), fill.recv_nodes());
  move.post(now);
  fetch.post(coarse, coarse_at);
  move.wait();
  fetch.wait();

  for (std::size_t k = 0; k < moved_from.size(); ++k) {
    const int r = fine_dec.owner_of(from_linear_index(moved_from[k], nf));
    const T* f =
        move.received().data() + (move.first_node_from(r) + moved.index_in(r, moved_from[k])) * Q;
    for (int i = 0; i < Q; ++i) next.component(0)[i * stride_next + moved_to[k]] = f[i];
  }
  // The new nodes: the prolongation of the interface without its time interpolation (both
  // levels are at the same time between coarse steps).
  for (StencilNode& e : stencil) {
    const int r = coarse_dec.owner_of(from_linear_index(e.node, nc));
    e.node = fetch.first_node_from(r) + fill.index_in(r, e.node);  // into the receive buffer
  }
  for (std::size_t n = 0; n < filled_to.size(); ++n) {
    double f[Q];
    Prolongation::interpolate_space(stencil.data() + first_entry[n],
                                    stencil.data() + first_entry[n + 1], fetch.received().data(),
                                    f);
    prolongation.change_lattice(f);
    for (int i = 0; i < Q; ++i) next.component(0)[i * stride_next + filled_to[n]] = T(f[i]);
  }
  return counts;
}

std::array<double, 3> offset_from_block_centre(const BlockGeometry& block,
                                               const std::array<double, 3>& centre) {
  std::array<double, 3> d{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    if (block.faces[a][0] == FaceKind::periodic) continue;  // the block spans the axis
    const int w = block.domain_cells[a];
    d[a] = centre[a] - (block.origin[a] + block.extent[a] / 2.0);
    if (block.periodic[a]) d[a] -= w * std::round(d[a] / w);  // nearest image
  }
  return d;
}

Index3 follow_shift(const BlockGeometry& block, const std::array<double, 3>& centre) {
  const std::array<double, 3> d = offset_from_block_centre(block, centre);
  Index3 by{0, 0, 0};
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) > 2) by[a] = 2 * int(std::lround(d[a] / 2));
  return by;
}

template BlockShiftCounts shift_fine_populations(MPI_Comm, const BlockGeometry&,
                                                 const BlockGeometry&, const Decomposition&,
                                                 const Field<double>&, const PopulationSlots&,
                                                 const Decomposition&, const Field<double>&,
                                                 Field<double>&, const Prolongation&);
template BlockShiftCounts shift_fine_populations(MPI_Comm, const BlockGeometry&,
                                                 const BlockGeometry&, const Decomposition&,
                                                 const Field<float>&, const PopulationSlots&,
                                                 const Decomposition&, const Field<float>&,
                                                 Field<float>&, const Prolongation&);

}  // namespace winglbm
