// Building a point-to-point plan between two decompositions: every rank knows what it needs
// from whom (it can compute the owners from the other level's decomposition), but not who
// needs what from it. One all-to-all of counts and one of the index lists tell it, once per
// plan; the per-step messages then carry values only.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace winglbm {

// `wanted[r]`: the items this rank needs from rank r of `comm` (one list per rank). Returns,
// per rank r, the items rank r needs from this one, in the order rank r listed them.
// Collective over `comm`.
std::vector<std::vector<std::int64_t>> exchange_wanted(
    MPI_Comm comm, const std::vector<std::vector<std::int64_t>>& wanted);

}  // namespace winglbm
