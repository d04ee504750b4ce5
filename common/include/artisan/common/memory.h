#pragma once
/// @file
/// Process-wide memory policy for the programs that model frame after frame.

namespace artisan {

/// Lets the allocator keep freed memory for reuse (glibc: blocks up to 32 MiB from the heap
/// instead of fresh mappings, and no trimming below 256 MiB free). Each modeling stage builds
/// buffers of megabytes (images, the mesh, per-region point sets, Jacobians); glibc maps a block
/// above its threshold afresh each time, and every page of it then faults in: a tenth to a fifth
/// of a frame's CPU time on a virtual machine. glibc raises that threshold by itself once it sees
/// such a block freed, so without this call a stage's speed depends on what ran before it.
/// Call once at the start of main; no effect elsewhere than glibc. Results do not change.
void retainFreedMemory();

}  // namespace artisan
