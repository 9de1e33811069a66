// The plan step of both interface directions: the nodes of one level that this rank needs
// (global linear indices, repeats allowed) asked of their owners in that level's
// decomposition, each answered with the owner's field offset (parallel/index_exchange.hpp).
#pragma once

#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/decomposition.hpp"
#include "winglbm/parallel/index_exchange.hpp"
#include "winglbm/refinement/block_geometry.hpp"

namespace winglbm {

// What the plans of both interface directions are built from: the block, the levels'
// decompositions and field layouts, and `comm`, a communicator over the ranks of both
// decompositions in their rank numbering.
template <class T>
struct InterfaceLevels {
  MPI_Comm comm;
  const BlockGeometry& block;
  const Decomposition& coarse;
  const Decomposition& fine;
  const Field<T>& coarse_layout;
  const Field<T>& fine_layout;
};

// Global linear index of node p on a level of n nodes per axis (x fastest), and back.
inline std::int64_t linear_index(const Index3& p, const Index3& n) {
  return (std::int64_t(p[2]) * n[1] + p[1]) * n[0] + p[0];
}
inline Index3 from_linear_index(std::int64_t g, const Index3& n) {
  return {int(g % n[0]), int((g / n[0]) % n[1]), int(g / (std::int64_t(n[0]) * n[1]))};
}

// The field offset, on this rank, of the node with global linear index g of a level of n nodes
// per axis decomposed as `level` (the node must be this rank's: the caller checks).
template <class T>
std::int64_t local_offset(std::int64_t g, const Decomposition& level, const Field<T>& layout,
                          const Index3& n) {
  const Index3 q = from_linear_index(g, n);
  return layout.index(q[0] - level.box.lo[0], q[1] - level.box.lo[1], q[2] - level.box.lo[2]);
}

// `level`: the decomposition and field layout of the level the nodes live on, `n` its global
// node counts; `who` names the caller in the error for a node asked of a rank that does not
// own it. Collective over `comm`.
template <class T>
WantedPlan plan_level_nodes(MPI_Comm comm, const std::vector<std::int64_t>& nodes,
                            const Decomposition& level, const Field<T>& layout, const Index3& n,
                            const char* who) {
  return plan_wanted(
      comm, nodes, [&](std::int64_t g) { return level.owner_of(from_linear_index(g, n)); },
      [&](std::int64_t g) {
        if (!level.box.contains(from_linear_index(g, n)))
          throw std::logic_error(std::string(who) + ": asked for a node this rank does not own");
        return local_offset(g, level, layout, n);
      });
}

}  // namespace winglbm
