/* scene_shapes.c — the moving content of a virtual-lab frame, drawn with
 * a depth buffer through the camera's lens: tubes (limbs, torso, cube rods)
 * as shaded round-cone impostors, ellipsoids (hand, head) ray-cast along
 * each pixel's undistorted ray, and the retro-reflective balls — radially
 * symmetric bright discs about their projected centre, optionally smeared
 * along their motion during the exposure, whose visible fraction is the
 * occlusion truth. See scene_private.h and vlab_scene.h. */
#include "scene_private.h"

#include <math.h>

static double focal(const AdVlabScene *sc) { return 0.5 * (sc->cam.fx_px + sc->cam.fy_px); }

/* Clipped pixel box [i0, i1] × [j0, j1] of a point ± half px; 0 if empty. */
static int pixel_box(const AdVlabScene *sc, double u0, double u1, double v0, double v1, int *i0,
                     int *i1, int *j0, int *j1)
{
  double a = fmax(floor(u0), 0.0), b = fmin(ceil(u1), sc->w - 1.0);
  double c = fmax(floor(v0), 0.0), d = fmin(ceil(v1), sc->h - 1.0);
  if (!(a <= b && c <= d))
    return 0;
  *i0 = (int)a;
  *i1 = (int)b;
  *j0 = (int)c;
  *j1 = (int)d;
  return 1;
}

/* One round-cone piece; cap_a / cap_b: whether it is rounded at that end
 * (not where it continues another piece, which would draw a seam). */
static void tube_piece(AdVlabScene *sc, AdImageRGB *img, AdVec3 A, AdVec3 B, double ra, double rb,
                       int cap_a, int cap_b, AdRgb albedo, double shine)
{
  double ua, va, ub, vb, f = focal(sc);
  double za = ad_vlab_depth(&sc->cam, A), zb = ad_vlab_depth(&sc->cam, B);
  if (!(za > 0.05 && zb > 0.05) || ad_vlab_project(&sc->cam, A, &ua, &va) != 0 ||
      ad_vlab_project(&sc->cam, B, &ub, &vb) != 0)
    return;
  double Ra = ra * f / za, Rb = rb * f / zb, m = fmax(Ra, Rb) + 1.0;
  int i0, i1, j0, j1;
  if (!(fabs(ua) + fabs(ub) + fabs(va) + fabs(vb) < 1e6) ||
      !pixel_box(sc, fmin(ua, ub) - m, fmax(ua, ub) + m, fmin(va, vb) - m, fmax(va, vb) + m, &i0,
                 &i1, &j0, &j1))
    return;
  double ex = ub - ua, ey = vb - va, L2 = ex * ex + ey * ey;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      double px = i + 0.5 - ua, py = j + 0.5 - va;
      double t = L2 > 0 ? (px * ex + py * ey) / L2 : 0.0;
      /* Where the piece continues another, it extends straight a little
       * (filling the wedge of a bend) instead of ending in a round cap. */
      int straight = (t < 0 && !cap_a) || (t > 1 && !cap_b);
      double tu = t;
      t = t < 0 ? 0 : t > 1 ? 1 : t;
      double R = Ra + t * (Rb - Ra);
      if (straight && (tu - t) * (tu - t) * L2 > R * R)
        continue;
      double tt = straight ? tu : t;
      double dx = px - tt * ex, dy = py - tt * ey, d = sqrt(dx * dx + dy * dy);
      if (!(R > 0) || d >= R + 0.5)
        continue;
      double s = fmin(d / R, 1.0), nz = sqrt(1.0 - s * s);
      size_t k = (size_t)j * (size_t)sc->w + (size_t)i;
      double z = za + t * (zb - za) - (ra + t * (rb - ra)) * nz;
      if (!(z < (double)sc->depth[k]))
        continue;
      double alpha = fmin(1.0, R + 0.5 - d);
      AdVec3 n = ad_m3_tmul_v(sc->cam.R_cam_ground,
                              ad_v3(d > 0 ? dx / d * s : 0, d > 0 ? dy / d * s : 0, -nz));
      AdVec3 view = ad_scene_ray(sc, i, j);
      AdRgb c = ad_rgb_scale(albedo, ad_scene_diffuse(n));
      double sp = shine * ad_scene_specular(n, view, 24.0);
      c = ad_rgb(c.r + sp, c.g + sp, c.b + sp);
      ad_scene_put(img->pixels + 3 * k, c, alpha);
      if (alpha >= 0.5)
        sc->depth[k] = (float)z;
    }
}

void ad_scene_draw_tube(AdVlabScene *sc, AdImageRGB *img, const AdVec3 *axis, const double *r_m,
                        int n, AdRgb albedo, double shine)
{
  for (int k = 0; k + 1 < n; k++)
    tube_piece(sc, img, axis[k], axis[k + 1], r_m[k], r_m[k + 1], k == 0, k + 2 == n, albedo,
               shine);
}

void ad_scene_draw_ellipsoid(AdVlabScene *sc, AdImageRGB *img, AdVec3 centre, AdMat3 R,
                             AdVec3 semi, AdRgb albedo, double hair, AdRgb top)
{
  double uc, vc, zc = ad_vlab_depth(&sc->cam, centre), f = focal(sc);
  if (!(zc > 0.2) || ad_vlab_project(&sc->cam, centre, &uc, &vc) != 0)
    return;
  double big = fmax(semi.x, fmax(semi.y, semi.z)), mean = (semi.x + semi.y + semi.z) / 3.0;
  double rpx = 1.25 * big * f / (zc - big) + 2.0;
  int i0, i1, j0, j1;
  if (!pixel_box(sc, uc - rpx, uc + rpx, vc - rpx, vc + rpx, &i0, &i1, &j0, &j1))
    return;
  AdVec3 o = ad_m3_tmul_v(R, ad_v3_sub(sc->cam.centre_m, centre));
  o = ad_v3(o.x / semi.x, o.y / semi.y, o.z / semi.z);
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      AdVec3 D = ad_scene_ray(sc, i, j), d = ad_m3_tmul_v(R, D);
      d = ad_v3(d.x / semi.x, d.y / semi.y, d.z / semi.z);
      double a = ad_v3_dot(d, d), b = ad_v3_dot(o, d), c = ad_v3_dot(o, o) - 1.0;
      double ts = -b / a, dmin2 = c + 1.0 - b * b / a, dmin = sqrt(fmax(dmin2, 0.0));
      double px_scaled = ts / f / mean; /* one pixel, in units of the semi-axes */
      double alpha = (1.0 - dmin) / px_scaled + 0.5;
      if (!(alpha > 0) || !(ts > 0))
        continue;
      alpha = fmin(alpha, 1.0);
      double disc = b * b - a * c, t = ts;
      AdVec3 p;
      if (disc > 0) {
        t = (-b - sqrt(disc)) / a;
        p = ad_v3_add(o, ad_v3_scale(d, t));
      } else {
        p = ad_v3_add(o, ad_v3_scale(d, ts));
        p = ad_v3_scale(p, dmin > 0 ? 1.0 / dmin : 1.0);
      }
      size_t k = (size_t)j * (size_t)sc->w + (size_t)i;
      if (!(t > 0) || !(t < (double)sc->depth[k]))
        continue;
      AdVec3 n = ad_v3_unit(ad_m3_mul_v(R, ad_v3(p.x / semi.x, p.y / semi.y, p.z / semi.z)));
      AdRgb base = albedo;
      if (hair < 1.0 && n.z > hair - 0.15)
        base = ad_rgb_mix(albedo, top, fmin(1.0, (n.z - hair + 0.15) / 0.3));
      AdRgb col = ad_rgb_scale(base, ad_scene_diffuse(n));
      double sp = 0.12 * ad_scene_specular(n, D, 20.0);
      ad_scene_put(img->pixels + 3 * k, ad_rgb(col.r + sp, col.g + sp, col.b + sp), alpha);
      if (alpha >= 0.5)
        sc->depth[k] = (float)t;
    }
}

#define BALL_SUB 4   /* supersamples per pixel side */
#define BALL_BLUR 5  /* positions along the motion during the exposure */
#define BALL_EDGE_PX 0.9

AdVlabBallTruth ad_scene_draw_ball(AdVlabScene *sc, AdImageRGB *img, AdVec3 X, double r_m,
                                   const AdVec3 *prev, const AdVec3 *next, double mount_m)
{
  AdVlabBallTruth tr = {NAN, NAN, 0.0};
  double z0 = ad_vlab_depth(&sc->cam, X);
  if (!ad_v3_isfinite(X) || !(z0 > 0.05) || ad_vlab_project(&sc->cam, X, &tr.u_px, &tr.v_px) != 0)
    return tr;
  double R = r_m * focal(sc) / z0;
  double cu[BALL_BLUR], cv[BALL_BLUR];
  int nk = 1;
  cu[0] = tr.u_px;
  cv[0] = tr.v_px;
  if (prev && next && sc->opt.shutter > 0 && ad_v3_isfinite(*prev) && ad_v3_isfinite(*next)) {
    nk = BALL_BLUR;
    for (int k = 0; k < nk; k++) {
      double tau = ((double)k / (nk - 1) - 0.5) * sc->opt.shutter;
      AdVec3 P = tau < 0 ? ad_v3_add(X, ad_v3_scale(ad_v3_sub(X, *prev), tau))
                         : ad_v3_add(X, ad_v3_scale(ad_v3_sub(*next, X), tau));
      if (ad_vlab_project(&sc->cam, P, &cu[k], &cv[k]) != 0) {
        cu[k] = tr.u_px;
        cv[k] = tr.v_px;
      }
    }
  }
  double umin = cu[0], umax = cu[0], vmin = cv[0], vmax = cv[0];
  for (int k = 1; k < nk; k++) {
    umin = fmin(umin, cu[k]);
    umax = fmax(umax, cu[k]);
    vmin = fmin(vmin, cv[k]);
    vmax = fmax(vmax, cv[k]);
  }
  double m = R + BALL_EDGE_PX + 1.0;
  /* The disc's samples, for the seen fraction (those off the image count as hidden). */
  double n_disc = 0, n_seen = 0;
  for (double y = floor(tr.v_px - R) - 1; y <= tr.v_px + R + 1; y += 1.0 / BALL_SUB)
    for (double x = floor(tr.u_px - R) - 1; x <= tr.u_px + R + 1; x += 1.0 / BALL_SUB)
      {
        double dx = x + 0.5 / BALL_SUB - tr.u_px, dy = y + 0.5 / BALL_SUB - tr.v_px;
        n_disc += dx * dx + dy * dy < R * R;
      }
  int i0, i1, j0, j1;
  if (!(fabs(umin) + fabs(vmax) < 1e6) ||
      !pixel_box(sc, umin - m, umax + m, vmin - m, vmax + m, &i0, &i1, &j0, &j1))
    return tr;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      size_t k = (size_t)j * (size_t)sc->w + (size_t)i;
      double zpix = sc->depth[k];
      double cov = 0, lum = 0;
      int n_front = 0, n_in = 0;
      for (int b = 0; b < BALL_SUB; b++)
        for (int a = 0; a < BALL_SUB; a++) {
          double x = i + (a + 0.5) / BALL_SUB, y = j + (b + 0.5) / BALL_SUB;
          /* This sample's point of the ball is in front of what the pixel
           * shows (skin, a rod, another ball)? */
          double dx0 = x - tr.u_px, dy0 = y - tr.v_px, s2 = (dx0 * dx0 + dy0 * dy0) / (R * R);
          /* The ball's front at the nearest of its positions (the arm
           * moves with it during the exposure, but is drawn at mid-time). */
          double s2m = s2;
          for (int q = 1; q < nk; q++) {
            double ex = x - cu[q], ey = y - cv[q];
            s2m = fmin(s2m, (ex * ex + ey * ey) / (R * R));
          }
          double zb = z0 - r_m * sqrt(s2m < 1 ? 1 - s2m : 0.0);
          if (!(zb < zpix + mount_m))
            continue;
          n_front++;
          n_in += s2 < 1;
          for (int q = 0; q < nk; q++) {
            double dx = x - cu[q], dy = y - cv[q], d = sqrt(dx * dx + dy * dy);
            double fv = (R - d) / BALL_EDGE_PX + 0.5;
            fv = fv < 0 ? 0 : fv > 1 ? 1 : fv;
            double rr = d / R;
            cov += fv;
            lum += fv * (0.90 + 0.10 * (rr < 1 ? 1 - rr * rr : 0));
          }
        }
      n_seen += n_in;
      if (!(cov > 0))
        continue;
      double alpha = cov / (BALL_SUB * BALL_SUB * nk), level = lum / cov;
      ad_scene_put(img->pixels + 3 * k, ad_rgb(level, level, 1.02 * level), alpha);
      if (alpha >= 0.5 && n_front == BALL_SUB * BALL_SUB)
        sc->depth[k] = (float)(z0 - r_m * 0.5);
    }
  tr.seen = n_disc > 0 ? fmin(1.0, n_seen / n_disc) : 0.0;
  return tr;
}
