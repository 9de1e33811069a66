// Inlining that the sweeps' speed depends on.
#pragma once

// A collision operator's apply and its helpers, inlined into the sweep that calls them: out of
// line, the 15 vector lines of populations go through memory at each call (written, read back,
// written again), and GCC 12 left them out of line (a call per line of nodes, 2026-12-17:
// docs/design/kernel.md). The arithmetic is the same either way.
#define WINGLBM_INLINE [[gnu::always_inline]] inline
