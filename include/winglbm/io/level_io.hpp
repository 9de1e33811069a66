// A level's part of the field and checkpoint files: every rank writes (and reads) the
// hyperslab of its own box of global datasets, so files do not depend on the rank count.
#pragma once

#include <hdf5.h>

#include <array>
#include <cstddef>
#include <string>

#include "winglbm/lbm/level.hpp"

namespace winglbm {

// Where a level's nodes sit in the domain, in fine-lattice units.
struct LevelPlacement {
  std::array<double, 3> origin{0, 0, 0};  // position of global node (0, 0, 0)
  double spacing = 1.0;                   // 1 on the fine level, 2 on the coarse one
};

// Group `name` with datasets u (nz, ny, nx, 3), p (nz, ny, nx) and Q (nz, ny, nx), in lattice
// units of the fine level (u in units of c, p the lattice pressure of eq. (A.5), Q in fine
// steps^-2), and attributes origin and spacing (x, y, z order), Q_convention; node positions
// x, y, z and `component` as dimension scales of u, p, Q; units and long_name on each. Collective.
template <class T>
void write_level_fields(hid_t file, const std::string& name, const Level<T>& level,
                        const LevelPlacement& placement);
// The memory write_level_fields holds while it writes a rank's box of `owned` nodes (u in
// double with ghost layers for Q's differences; u, p, Q as float), freed when it returns: what
// a field file adds to a run's memory, for `winglbm check`.
std::size_t level_fields_bytes(const Index3& owned);

// Group `name` with dataset f (15, nz, ny, nx) in the level's precision and attributes
// nodes (x, y, z). Collective.
template <class T>
void write_level_populations(hid_t file, const std::string& name, const Level<T>& level);
// Fills this rank's box from a group written by write_level_populations on any rank count;
// throws std::runtime_error when the level's node counts differ.
template <class T>
void read_level_populations(hid_t file, const std::string& name, Level<T>& level);

}  // namespace winglbm
