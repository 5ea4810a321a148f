/* media_matrix_cases.h — the files of the conformance matrix
 * (test_media_matrix.c): how ffmpeg makes each one and what ArmDyn must
 * find in it. */
#ifndef MEDIA_MATRIX_CASES_H
#define MEDIA_MATRIX_CASES_H

#include <stddef.h>

#define MX_FRAMES 40 /* frames of every source */
#define MX_RATE 25.0 /* Hz */

typedef struct {
  const char *name;      /* output file */
  const char *encoders;  /* encoders it needs, space separated */
  const char *pre;       /* a first ffmpeg step making @TMP@, or NULL */
  const char *args;      /* the ffmpeg step making @OUT@ */
  int w, h;              /* frame size (0: 160 × 120) */
  const char *codec;     /* AdVideoInfo.codec */
  long frames, offset;   /* frames expected (0: N); code of frame 0 */
  int rotation, vfr;     /* rotation: the `rotate` tag given to ffmpeg */
  double max_diff;       /* frame 0 against the painted frame, mean levels (0: 6) */
} MxCase;

/* @RAW@ the coded frames (w × h, 25 Hz), @RAW2@ 80 × 60 frames coded from
 * 2000, @SINE@ 2 s of a 440 Hz tone, @SRT@ a subtitle file, @PNG@ a still,
 * @TMP@ an intermediate file, @OUT@ the file checked. */
extern const MxCase mx_cases[];
extern const size_t mx_n_cases;

#endif
