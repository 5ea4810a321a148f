/* media_damage_copy.h — a damaged copy of a video (test_media_damage.c,
 * bench-media-damage): one packet zeroed over its middle quarter, two bits
 * flipped in each of 3 bytes, cut to half its size, or left out. */
#ifndef MEDIA_DAMAGE_COPY_H
#define MEDIA_DAMAGE_COPY_H

typedef enum { MD_ZERO, MD_FLIP, MD_CUT, MD_LOSE, MD_COUNT } MdDamage;

/* Copies `in` to `out` (the same container, by out's extension), packet
 * `target` of the video stream (decode order) damaged by `d`; 0 on
 * success. */
int md_damage_copy(const char *in, const char *out, long target, MdDamage d);

#endif
