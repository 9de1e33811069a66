#include "winglbm/parallel/face_exchange.hpp"

namespace winglbm {

namespace {

int face_direction(int axis, int side) {
  Index3 d{0, 0, 0};
  d[axis] = side;
  return direction_index(d[0], d[1], d[2]);
}

// The owned layer next to face (axis, side), or the ghost layer beyond it.
Box face_layer(const Index3& n, int axis, int side, bool ghost) {
  Box b{{0, 0, 0}, n};
  const int at = ghost ? (side > 0 ? n[axis] : -1) : (side > 0 ? n[axis] - 1 : 0);
  b.lo[axis] = at;
  b.hi[axis] = at + 1;
  return b;
}

}  // namespace

bool FaceExchange::has_neighbour(int axis, int side) const {
  return dec_.neighbour[face_direction(axis, side)] != MPI_PROC_NULL;
}

void FaceExchange::exchange(Field<double>& f) const {
  const Index3 n = f.interior();
  const int comps = f.components();
  std::vector<std::vector<double>> send(6), recv(6);
  std::vector<MPI_Request> requests;
  requests.reserve(12);
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      const int k = 2 * axis + (side > 0);
      const int to = dec_.neighbour[face_direction(axis, side)];
      const int from = dec_.neighbour[face_direction(axis, -side)];
      // Data sent towards +axis fills the receiver's ghost layer on its -axis side.
      const Box out = face_layer(n, axis, side, false);
      const Box in = face_layer(n, axis, -side, true);
      if (from != MPI_PROC_NULL) {
        recv[k].resize(std::size_t(in.cells()) * comps);
        requests.emplace_back();
        MPI_Irecv(recv[k].data(), int(recv[k].size()), MPI_DOUBLE, from, k, dec_.comm,
                  &requests.back());
      }
      if (to != MPI_PROC_NULL) {
        send[k].reserve(std::size_t(out.cells()) * comps);
        for (int c = 0; c < comps; ++c)
          for_each_node(out, [&](int x, int y, int z) { send[k].push_back(f(c, x, y, z)); });
        requests.emplace_back();
        MPI_Isend(send[k].data(), int(send[k].size()), MPI_DOUBLE, to, k, dec_.comm,
                  &requests.back());
      }
    }
  MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      const int k = 2 * axis + (side > 0);
      if (recv[k].empty()) continue;
      const Box in = face_layer(n, axis, -side, true);
      const double* v = recv[k].data();
      for (int c = 0; c < comps; ++c)
        for_each_node(in, [&](int x, int y, int z) { f(c, x, y, z) = *v++; });
    }
}

std::array<std::array<bool, 2>, 3> FaceExchange::neighbours() const {
  std::array<std::array<bool, 2>, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = {has_neighbour(a, -1), has_neighbour(a, +1)};
  return n;
}

}  // namespace winglbm
