#include "winglbm/io/level_io.hpp"

#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "winglbm/analysis/qcriterion.hpp"
#include "winglbm/io/descriptions.hpp"
#include "winglbm/io/hdf5.hpp"
#include "winglbm/parallel/face_exchange.hpp"

namespace winglbm {

namespace {

template <class T>
h5::NodeLayout layout_of(const Level<T>& level, int components, bool components_first) {
  const Decomposition& d = level.decomposition();
  return h5::NodeLayout{d.global, d.box, components, components_first};
}

}  // namespace

std::size_t level_fields_bytes(const Index3& owned) {
  const std::size_t cells = std::size_t(owned[0]) * owned[1] * owned[2];
  return Field<double>::bytes_for(3, owned) + 5 * sizeof(float) * cells;
}

template <class T>
void write_level_fields(hid_t file, const std::string& name, const Level<T>& level,
                        const LevelPlacement& placement) {
  // One pass over the populations, row by row (a row of f_i is contiguous whatever the parity):
  // u and p as float in the file's order, and u in double with ghost layers for Q's
  // differences. The values are those of moments_at, converted to float once.
  const Field<T>& f = level.populations();
  const Index3 n = f.interior();
  const std::size_t cells = std::size_t(n[0]) * n[1] * n[2];
  Field<double> u(3, n, Field<double>::Uninitialised{});  // ghosts set by the exchange below
  // The file's buffers, uninitialised (written in full) and on huge pages.
  const LargeArray<float> u_out = allocate_large<float>(3 * cells),
                          p_out = allocate_large<float>(cells),
                          q_out = allocate_large<float>(cells);
  const T* base = f.component(0);
  const auto& at = level.slots().at;
  std::size_t k = 0;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y) {
      const T* row = base + f.index(0, y, z);
      for (int x = 0; x < n[0]; ++x, ++k) {
        T fi[d3q15::Q];
        for (int i = 0; i < d3q15::Q; ++i) fi[i] = row[at[i] + x];
        const d3q15::Moments m = d3q15::moments(fi);
        p_out[k] = float(m.p);
        u_out[3 * k] = float(m.ux);
        u_out[3 * k + 1] = float(m.uy);
        u_out[3 * k + 2] = float(m.uz);
        u(0, x, y, z) = m.ux;
        u(1, x, y, z) = m.uy;
        u(2, x, y, z) = m.uz;
      }
    }
  const FaceExchange faces(level.decomposition());
  faces.exchange(u);
  q_criterion(u, faces.neighbours(), placement.spacing, q_out.get());

  h5::Handle group = h5::create_group(file, name);
  h5::write_attribute(group, "origin",
                      std::vector<double>(placement.origin.begin(), placement.origin.end()));
  h5::write_attribute(group, "spacing", std::vector<double>(3, placement.spacing));
  h5::write_attribute(group, "Q_convention", std::string(kQConvention));
  h5::write_nodes_buffer(group, "u", layout_of(level, 3, false), u_out.get());
  h5::write_nodes_buffer(group, "p", layout_of(level, 1, false), p_out.get());
  h5::write_nodes_buffer(group, "Q", layout_of(level, 1, false), q_out.get());

  // Coordinates as dimension scales, so xarray sees (z, y, x, component) with positions.
  const Decomposition& d = level.decomposition();
  const bool writer = d.rank == 0;
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c(std::size_t(d.global[a]));
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = placement.origin[a] + i * placement.spacing;
    h5::write_array(group, axes[a], H5T_NATIVE_DOUBLE, {hsize_t(c.size())}, c, writer);
  }
  h5::write_array(group, "component", H5T_STD_I32LE, {3}, {0, 1, 2}, writer);
  for (const char* s : {"x", "y", "z", "component"}) h5::make_scale(group, s);
  h5::attach_scales(group, "u", {"z", "y", "x", "component"});
  for (const char* s : {"p", "Q"}) h5::attach_scales(group, s, {"z", "y", "x"});
  for (const char* s : {"u", "p", "Q", "x", "y", "z", "component"}) {
    const Description dsc = describe_field(s);
    h5::describe(group, s, dsc.units, dsc.long_name);
  }
}

template <class T>
void write_level_populations(hid_t file, const std::string& name, const Level<T>& level) {
  h5::Handle group = h5::create_group(file, name);
  const Index3& g = level.decomposition().global;
  h5::write_attribute(group, "nodes",
                      std::vector<double>{double(g[0]), double(g[1]), double(g[2])});
  // f_i in canonical order whatever the level's parity, so that any checkpoint reads back; a
  // row of f_i is contiguous in the storage (population_slots.hpp).
  const Field<T>& f = level.populations();
  const std::size_t row_bytes = std::size_t(f.interior()[0]) * sizeof(T);
  h5::write_rows<T>(group, "f", layout_of(level, d3q15::Q, true), [&](int c, int y, int z, T* out) {
    std::memcpy(out, f.component(0) + level.slots().at[c] + f.index(0, y, z), row_bytes);
  });
}

template <class T>
void read_level_populations(hid_t file, const std::string& name, Level<T>& level) {
  h5::Handle group = h5::open_group(file, name);
  const Index3& g = level.decomposition().global;
  const auto nodes = h5::read_attribute_doubles(group, "nodes");
  if (nodes.size() != 3 || nodes[0] != g[0] || nodes[1] != g[1] || nodes[2] != g[2])
    throw std::runtime_error("checkpoint level " + name + " has another number of nodes");
  Field<T>& f = level.populations();
  const std::size_t row_bytes = std::size_t(f.interior()[0]) * sizeof(T);
  h5::read_rows<T>(
      group, "f", layout_of(level, d3q15::Q, true), [&](int c, int y, int z, const T* in) {
        std::memcpy(f.component(0) + level.slots().at[c] + f.index(0, y, z), in, row_bytes);
      });
}

template void write_level_fields(hid_t, const std::string&, const Level<double>&,
                                 const LevelPlacement&);
template void write_level_fields(hid_t, const std::string&, const Level<float>&,
                                 const LevelPlacement&);
template void write_level_populations(hid_t, const std::string&, const Level<double>&);
template void write_level_populations(hid_t, const std::string&, const Level<float>&);
template void read_level_populations(hid_t, const std::string&, Level<double>&);
template void read_level_populations(hid_t, const std::string&, Level<float>&);

}  // namespace winglbm
