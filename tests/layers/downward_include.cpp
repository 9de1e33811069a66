// parallel/ may use grid/ (declared): this compiles (tests/layers/CMakeLists.txt).
#include "winglbm/grid/box.hpp"
#include "winglbm/parallel/decomposition.hpp"

int layers_downward_nodes(const winglbm::Box& b) { return int(b.cells()); }
