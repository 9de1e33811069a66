// parallel/ may not use io/ (above it): this must fail to compile, as
// parallel/decomposition.cpp did when it took ConfigError from io/config.hpp.
#include "winglbm/io/config.hpp"
#include "winglbm/parallel/decomposition.hpp"

void layers_upward_refuse() { throw winglbm::ConfigError("parallel.ranks"); }
