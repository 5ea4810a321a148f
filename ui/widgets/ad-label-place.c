/* ad-label-place.c — the labels' places (see the header): beside its point
 * where it covers no other label or point (upper right, lower right, upper
 * left, lower left, right, left, above, below: the first free one);
 * failing that, further out in the same eight directions, ring after ring
 * (drawn with a line to its point); failing that, none — only a
 * highlighted point's label, placed first, is always placed (where it
 * covers least), or every label when the caller asks.
 * Markers a few pixels apart (UA1–UA3) had their labels stacked
 * unreadably; the static trial's 16 markers at the default zoom covered
 * each other's labels (look6's tour); the cube sketch's top row crowded
 * where the camera sees the top face almost edge-on (look13). */
#include "config.h"

#include "ad-label-place.h"

#include <math.h>
#include <string.h>

static double overlap(const double a[4], const double b[4])
{
  double w = MIN(a[2], b[2]) - MAX(a[0], b[0]), h = MIN(a[3], b[3]) - MAX(a[1], b[1]);
  return w > 0 && h > 0 ? w * h : 0;
}

static void label_candidate(int ring, int k, double r, double x, double y, double w, double h,
                            double b[4])
{
  if (ring == 0) {
    const double cand[8][2] = {{x + 1.6 * r, y - 3.4 * r},     {x + 1.6 * r, y + 1.0 * r},
                               {x - 1.6 * r - w, y - 3.4 * r}, {x - 1.6 * r - w, y + 1.0 * r},
                               {x + 1.8 * r, y - h / 2},       {x - 1.8 * r - w, y - h / 2},
                               {x - w / 2, y - 1.4 * r - h},   {x - w / 2, y + 1.4 * r}};
    b[0] = cand[k][0], b[1] = cand[k][1];
  } else {
    /* sideways first: the labels standing off make columns beside the
     * points, their lines short and level */
    static const int dir[8][2] = {{1, 0},  {-1, 0}, {1, -1}, {-1, -1},
                                  {1, 1},  {-1, 1}, {0, -1}, {0, 1}};
    double d = (1.0 + 3.0 * ring) * r; /* 4 r, 7 r, 10 r … */
    double ax = x + dir[k][0] * d, ay = y + dir[k][1] * d;
    b[0] = dir[k][0] > 0 ? ax : dir[k][0] < 0 ? ax - w : ax - w / 2;
    b[1] = dir[k][1] > 0 ? ay : dir[k][1] < 0 ? ay - h : ay - h / 2;
  }
  b[2] = b[0] + w, b[3] = b[1] + h;
}

/* A leader line from (x, y) to box b as points every 3 px from 1.6 ×
 * radius_px off the point (n ≤ cap written to xy); the line ends where box
 * b is nearest. */
static int leader_points(double x, double y, const double b[4], double radius_px, double *xy,
                         int cap)
{
  double tx = CLAMP(x, b[0], b[2]), ty = CLAMP(y, b[1], b[3]);
  double d = hypot(tx - x, ty - y), start = 1.6 * radius_px;
  int n = 0;
  for (double t = start; t < d - 1 && n < cap; t += 3, n++)
    xy[2 * n] = x + (tx - x) * t / d, xy[2 * n + 1] = y + (ty - y) * t / d;
  return n;
}

#define LEADER_CAP 64

void ad_label_place(AdLabelSpot *spots, guint n, double radius_px, double vw, double vh,
                    int rings, gboolean keep_all)
{
  const double r = radius_px;
  typedef struct {
    double b[4];
  } Box;
  GArray *taken = g_array_sized_new(FALSE, FALSE, sizeof(Box), 2 * n);
  for (guint i = 0; i < n; i++) {
    AdLabelSpot *p = &spots[i];
    Box b = {{p->x - 1.2 * r, p->y - 1.2 * r, p->x + 1.2 * r, p->y + 1.2 * r}};
    g_array_append_val(taken, b);
    memset(p->box, 0, sizeof p->box);
    p->leader = FALSE;
  }
  /* The highlighted point first: its label gets the first free place. */
  for (int pass = 0; pass < 2; pass++)
    for (guint i = 0; i < n; i++) {
      AdLabelSpot *p = &spots[i];
      if (!(p->w > 0) || (pass == 0) != (p->highlight != FALSE))
        continue;
      double x = p->x, y = p->y, lw = p->w, lh = p->h, bb[4] = {0};
      double best = INFINITY, best_box = INFINITY, best_line = INFINITY;
      int best_ring = 0;
      for (int ring = 0; ring < MAX(rings, 1) && best > 0; ring++)
        for (int k = 0; k < 8 && best > 0; k++) {
          double b[4], cover = 0, crossing = 0;
          label_candidate(ring, k, r, x, y, lw, lh, b);
          for (guint j = 0; j < taken->len; j++)
            if (j != i)
              cover += overlap(b, g_array_index(taken, Box, j).b);
          /* a leader line may pass between points, not through a label
           * or another leader line (the boxes after the points') */
          double line[2 * LEADER_CAP];
          int nl = ring ? leader_points(x, y, b, r, line, LEADER_CAP) : 0;
          for (int q = 0; q < nl; q++)
            for (guint j = n; j < taken->len; j++) {
              const double *t = g_array_index(taken, Box, j).b;
              crossing += line[2 * q] > t[0] && line[2 * q] < t[2] && line[2 * q + 1] > t[1] &&
                                  line[2 * q + 1] < t[3]
                              ? 9.0
                              : 0.0;
            }
          /* off the view: as bad as covering its whole area */
          if (b[0] < 0 || b[1] < 0 || b[2] > vw || b[3] > vh)
            cover += lw * lh;
          /* keep_all: a label over nothing, even with its line crossing
           * others, before one over something (the cube's crowded top
           * row in a small sketch) */
          gboolean better = keep_all ? cover < best_box - 1e-9 ||
                                           (cover < best_box + 1e-9 && crossing < best_line - 1e-9)
                                     : cover + crossing < best - 1e-9;
          if (better) {
            best = cover + crossing, best_box = cover, best_line = crossing;
            best_ring = ring, memcpy(bb, b, sizeof b);
          }
        }
      if (best > 0 && !p->highlight && !keep_all)
        continue; /* no free place: no label */
      memcpy(p->box, bb, sizeof bb);
      p->leader = best_ring > 0;
      Box placed;
      memcpy(placed.b, p->box, sizeof placed.b);
      g_array_append_val(taken, placed);
      double line[2 * LEADER_CAP];
      int nl = p->leader ? leader_points(x, y, p->box, r, line, LEADER_CAP) : 0;
      for (int q = 0; q < nl; q++) { /* its line: 3 px squares later labels keep off */
        Box dot = {{line[2 * q] - 1.5, line[2 * q + 1] - 1.5, line[2 * q] + 1.5,
                    line[2 * q + 1] + 1.5}};
        g_array_append_val(taken, dot);
      }
    }
  g_array_unref(taken);
}
