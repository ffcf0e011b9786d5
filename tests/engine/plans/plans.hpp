// Engine-only plans whose frame hashes must match bit for bit on x86-64,
// arm64 and the Cortex-M4 image. Freestanding: no heap, no stdio.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::plans {

// Runs every plan and reports one line per plan, "NAME 0xHASH\n", through
// write (a hosted printf or a semihosting write). Returns the number of
// plans that failed to run (0 on success).
int run_all(void (*write)(const char* text));

}  // namespace mien::plans
