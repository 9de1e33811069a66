// What touching one node's 15 populations costs when the node lies on a block's x face, for
// two layouts of a level's populations (jobs/bench_line_layout.sh builds and runs it):
//   soa    the Field's (grid/field.hpp): component-major, a node's 15 populations in 15 lines
//          one component stride apart;
//   aosoa  blocks of 8 nodes with their 15 populations together (960 B in double): a node's 15
//          populations in 15 adjacent lines.
// Both touch the same number of lines per x-face node (15); the question is whether adjacent
// lines are cheaper than scattered ones, which is what an AoSoA rewrite of the kernel would buy
// the interface fill, the walls and the restriction's stores (docs/performance.md, 2026-12-24,
// fifth session). Each layout is timed twice: "cold", the x-face nodes of every plane after
// the whole field has left the caches (the interface fill's pass today), and "behind", the
// x-face nodes of plane z - 1 right after a sweep has read and written plane z (a fill riding
// behind the sweep). The box is the paper grid's fine block on one of two ranks: 121 nodes per
// row padded to 128, 123 rows (with the ghosts), 62 planes, in double. Not a test: a
// measurement, best of 7 repetitions, in ms and ns per line.
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace {

constexpr int kRow = 128, kRows = 123, kPlanes = 62, kQ = 15, kLanes = 8;
constexpr int kFaceX[2] = {1, 121};  // the row's first and last owned node (x + 1)

struct Layout {
  bool blocked;  // aosoa
  long stride;   // soa: the component stride (doubles)
  // Offset of population i of node (x + 1 = xi, row, plane).
  long at(int i, int xi, int row, int plane) const {
    const long node = (long(plane) * kRows + row) * kRow + xi;
    if (!blocked) return i * stride + node;
    return (node / kLanes) * kLanes * kQ + i * kLanes + node % kLanes;
  }
};

double* allocate(std::size_t doubles) {
  const std::size_t huge = 2u << 20;
  const std::size_t bytes = (doubles * sizeof(double) + huge - 1) / huge * huge;
  auto* p = static_cast<double*>(std::aligned_alloc(huge, bytes));
  if (!p) {
    std::perror("aligned_alloc");
    std::exit(1);
  }
  madvise(p, bytes, MADV_HUGEPAGE);  // as grid/large_array.hpp does
  std::memset(p, 0, bytes);
  return p;
}

}  // namespace

int main() {
  // The Field's component stride for this box (grid/field.hpp pads it against 4K aliasing):
  // 976,128 doubles plus 2 lines.
  const long plain = long(kRow) * kRows * kPlanes;
  const long stride = plain + 2 * kLanes;
  const std::size_t total = std::size_t(stride) * kQ;
  double* f = allocate(total);
  const std::size_t flush_doubles = std::size_t(256) << 20 >> 3;  // 256 MiB
  double* flush = allocate(flush_doubles);

  using clock = std::chrono::steady_clock;
  auto touch_plane = [&](const Layout& l, int plane) {
    for (int row = 0; row < kRows; ++row)
      for (int side = 0; side < 2; ++side)
        for (int i = 0; i < kQ; ++i) f[l.at(i, kFaceX[side], row, plane)] += 1.0;
  };
  typedef double Line __attribute__((vector_size(64)));
  auto sweep_plane = [&](const Layout& l, int plane) {  // every line of the plane, read and written
    const long first = l.at(0, 0, 0, plane);
    if (l.blocked) {
      Line* p = reinterpret_cast<Line*>(f + first);
      for (long k = 0; k < long(kRow) * kRows * kQ / kLanes; ++k) p[k] = p[k] * 0.999 + 1.0;
    } else {
      for (int i = 0; i < kQ; ++i) {
        Line* p = reinterpret_cast<Line*>(f + i * stride + first);
        for (long k = 0; k < long(kRow) * kRows / kLanes; ++k) p[k] = p[k] * 0.999 + 1.0;
      }
    }
  };
  const long lines = 2L * kRows * kPlanes * kQ;
  std::printf("x-face nodes %d, lines touched %ld (15 per node), field %.1f MiB\n",
              2 * kRows * kPlanes, lines, double(total) * 8 / (1 << 20));
  for (const bool blocked : {false, true}) {
    const Layout l{blocked, stride};
    double cold = 1e30, behind = 1e30;
    for (int rep = 0; rep < 7; ++rep) {
      for (std::size_t k = 0; k < flush_doubles; k += 8) flush[k] += 1.0;
      const auto t0 = clock::now();
      for (int z = 0; z < kPlanes; ++z) touch_plane(l, z);
      const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
      cold = ms < cold ? ms : cold;
      double in_sweep = 0;
      for (int z = 0; z < kPlanes; ++z) {
        sweep_plane(l, z);
        if (z == 0) continue;
        const auto a = clock::now();
        touch_plane(l, z - 1);
        in_sweep += std::chrono::duration<double, std::milli>(clock::now() - a).count();
      }
      const auto a = clock::now();
      touch_plane(l, kPlanes - 1);
      in_sweep += std::chrono::duration<double, std::milli>(clock::now() - a).count();
      behind = in_sweep < behind ? in_sweep : behind;
    }
    std::printf("%-6s cold   %.3f ms  %.2f ns per line\n", blocked ? "aosoa" : "soa", cold,
                cold * 1e6 / double(lines));
    std::printf("%-6s behind %.3f ms  %.2f ns per line\n", blocked ? "aosoa" : "soa", behind,
                behind * 1e6 / double(lines));
  }
  std::free(f);
  std::free(flush);
  return 0;
}
