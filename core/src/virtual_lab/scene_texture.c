/* scene_texture.c — the scene renderer's small helpers: integer hashing,
 * smooth value noise for wall, floor and skin textures, the workshop's
 * lighting (one key light from above and in front, plus ambient), pixel
 * rays and blending. See scene_private.h. */
#include "scene_private.h"

#include <math.h>

uint64_t ad_scene_hash(uint64_t x)
{
  /* splitmix64's finaliser: every input bit reaches every output bit. */
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double ad_scene_hash01(uint64_t seed, int64_t i, int64_t j)
{
  uint64_t h = ad_scene_hash(seed ^ ad_scene_hash((uint64_t)i * 0x632BE59BD9B4E019ull ^
                                                  ad_scene_hash((uint64_t)j)));
  return (double)(h >> 11) * 0x1.0p-53;
}

static double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

double ad_scene_value_noise(uint64_t seed, double x, double y)
{
  double fx = floor(x), fy = floor(y);
  int64_t i = (int64_t)fx, j = (int64_t)fy;
  double tx = smooth(x - fx), ty = smooth(y - fy);
  double a = ad_scene_hash01(seed, i, j), b = ad_scene_hash01(seed, i + 1, j);
  double c = ad_scene_hash01(seed, i, j + 1), d = ad_scene_hash01(seed, i + 1, j + 1);
  return (a + tx * (b - a)) + ty * ((c + tx * (d - c)) - (a + tx * (b - a)));
}

double ad_scene_fbm(uint64_t seed, double x, double y, int octaves)
{
  double sum = 0.0, amp = 0.5, norm = 0.0;
  for (int o = 0; o < octaves; o++) {
    sum += amp * ad_scene_value_noise(seed + (uint64_t)o * 7919u, x, y);
    norm += amp;
    amp *= 0.5;
    x *= 2.03;
    y *= 2.03;
  }
  return sum / norm;
}

/* Towards the key light: above, in front of and to the right of the
 * subject (lab frame), unit. */
static AdVec3 key_light(void) { return ad_v3(0.55, -0.35, 0.76); }

double ad_scene_diffuse(AdVec3 n)
{
  double l = ad_v3_dot(n, key_light());
  return 0.38 + 0.62 * (l > 0 ? l : 0.0) + 0.08 * (n.z > 0 ? n.z : 0.0);
}

double ad_scene_specular(AdVec3 n, AdVec3 view, double power)
{
  /* Blinn: half vector between the light and the direction to the eye. */
  AdVec3 hv = ad_v3_unit(ad_v3_sub(key_light(), ad_v3_unit(view)));
  double c = ad_v3_dot(n, hv);
  return c > 0 ? pow(c, power) : 0.0;
}

AdVec3 ad_scene_ray(const AdVlabScene *sc, int i, int j)
{
  const float *r = sc->ray + 2 * ((size_t)j * (size_t)sc->w + (size_t)i);
  return ad_m3_tmul_v(sc->cam.R_cam_ground, ad_v3(r[0], r[1], 1.0));
}

static unsigned char to8(double x)
{
  x = 255.0 * x;
  return (unsigned char)(x <= 0 ? 0 : x >= 255 ? 255 : (int)(x + 0.5));
}

void ad_scene_put(unsigned char *p, AdRgb c, double alpha)
{
  if (alpha >= 1.0) {
    p[0] = to8(c.r);
    p[1] = to8(c.g);
    p[2] = to8(c.b);
    return;
  }
  p[0] = to8(p[0] / 255.0 + alpha * (c.r - p[0] / 255.0));
  p[1] = to8(p[1] / 255.0 + alpha * (c.g - p[1] / 255.0));
  p[2] = to8(p[2] / 255.0 + alpha * (c.b - p[2] / 255.0));
}
