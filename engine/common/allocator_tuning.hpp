// Keeps freed memory in the process instead of handing it back to the kernel after every large
// free. With glibc's defaults, a block above the (dynamic) mmap threshold is mmap'ed and
// unmapped each time, and the top of a thread's heap is trimmed whenever 128 KB are free, so a
// simulation that allocates and frees a few hundred KB per step (the integrator's workspace, a
// compressor's tables, a case's output) page-faults on memory it just had: page faults that,
// with several simulations on several threads, also take the process's memory-map lock
// (measured: the 24-case study on 2 threads, 3.33 -> 3.07 s median; scripts/bench_study).
#pragma once

namespace tkasim {

// Call once, first thing in main(): mmap threshold 32 MB (glibc's maximum), trim threshold
// 256 MB. Returns false if the C library did not accept the settings (nothing else changes).
bool keepFreedMemoryInProcess();

}  // namespace tkasim
