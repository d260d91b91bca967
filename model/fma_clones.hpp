#pragma once
// PTA_FMA_CLONES: GCC compiles the marked function twice, with fused multiply-add (x86-64-v3) and without, and picks
// one at load time for the CPU. Clang (the sanitizer and fuzz build) does not clone templates; there the plain form
// serves.

#if defined(__clang__)
#define PTA_FMA_CLONES
#else
#define PTA_FMA_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
