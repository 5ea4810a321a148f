/* memory.h — how the process' allocator treats the memory an analysis
 * frees (implemented in src/common/memory.c; issue 9, 2026-12-18).
 *
 * An analysis of a 10 s trial takes and frees about 3.5 MB of temporaries
 * (the RTS kinematics' stores: 1.65 MB of frame stores, 0.8 MB of anchors,
 * …). glibc's malloc maps blocks above its mmap threshold (128 kB to start
 * with) on their own and unmaps them when freed, and gives the heap's free
 * top back to the kernel above its trim threshold (128 kB); freeing a
 * mapped block raises both (the trim threshold to twice the block), so
 * whether the next analysis finds its memory kept or comes back to fresh
 * pages depended on the order of the process' earlier allocations. In
 * bench-uncertainty's process it came back every time: 756 page faults and
 * 8–13 ms CPU per analysis against 2.3 ms of computation on the virtual
 * machine measured (about 10 µs a fault there; doc/kinematics.md, "Speed,
 * twelfth round").
 *
 * ad_memory_keep sets both thresholds once to where glibc's own rule
 * stops raising them (mmap 32 MB, trim 64 MB on 64-bit): blocks up to
 * 32 MB come from the heap and up to 64 MB of its free top stays with the
 * process. Process-wide; idempotent and thread-safe; ad_analysis_run calls
 * it. Elsewhere than glibc it does nothing. */
#ifndef ARMDYN_MEMORY_H
#define ARMDYN_MEMORY_H

void ad_memory_keep(void);

#endif
