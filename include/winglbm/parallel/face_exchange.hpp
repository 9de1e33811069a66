// Ghost exchange of a node field (velocity, pressure, ...) across the six faces of each box:
// each ghost face layer gets the neighbour's adjacent owned layer. Enough for the first
// derivatives of central differences; beyond a non-periodic domain face (no neighbour) the
// ghosts are left alone and `has_neighbour` says so, so that callers switch to one-sided
// differences there.
#pragma once

#include <mpi.h>

#include <array>
#include <vector>

#include "winglbm/grid/field.hpp"
#include "winglbm/parallel/decomposition.hpp"

namespace winglbm {

class FaceExchange {
 public:
  explicit FaceExchange(const Decomposition& decomposition) : dec_(decomposition) {}
  // Collective over the decomposition's communicator.
  void exchange(Field<double>& f) const;
  // Whether the ghost layer beyond face (axis, side) holds a neighbour's values.
  bool has_neighbour(int axis, int side) const;
  // has_neighbour of every face: [axis][0] the low side, [axis][1] the high side.
  std::array<std::array<bool, 2>, 3> neighbours() const;

 private:
  const Decomposition& dec_;
};

}  // namespace winglbm
