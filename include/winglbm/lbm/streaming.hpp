// How a level stores its populations across a step: two arrays and the fused push sweep
// (stream_collide.hpp), or one array streamed in place (stream_collide_aa.hpp, about half the
// memory). Both give bitwise the same populations.
#pragma once

namespace winglbm {

enum class Streaming { two_array, aa };

}  // namespace winglbm
