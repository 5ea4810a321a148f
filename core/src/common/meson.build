core_sources += files(
  'status.c',
  'linalg.c',
  'simd.c',
  'memory.c',
)
