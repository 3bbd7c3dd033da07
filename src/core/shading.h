// Blinn-Phong shading from the gradient; two-sided, so surfaces lit from behind are not black.
#pragma once

#include "core/vec.h"

namespace volcast::core {

struct ShadingParams {
  float ambient = 0.25f;
  float diffuse = 0.7f;
  float specular = 0.35f;
  float shininess = 32.0f;
  int enabled = 1;
  // Below this gradient magnitude (per world unit, sample units) the normal is noise: no shading.
  float minGradient = 1e-4f;
};

// colorPremul: premultiplied rgb of the sample; alpha: its opacity; grad: world-space gradient;
// toEye and toLight: unit vectors from the sample. Returns the shaded premultiplied rgb.
VOLCAST_HDI Vec3 blinnPhong(Vec3 colorPremul, float alpha, Vec3 grad, Vec3 toEye, Vec3 toLight,
                            const ShadingParams& p) {
  const float g = length(grad);
  if (g < p.minGradient) return colorPremul * (p.ambient + p.diffuse);
  Vec3 n = grad * (-1.0f / g);  // points from dense to sparse: the outward surface normal
  if (dot(n, toEye) < 0.0f) n = -n;
  const float diff = maxf(dot(n, toLight), 0.0f);
  const Vec3 h = normalize(toEye + toLight);
  const float nh = maxf(dot(n, h), 0.0f);
  const float spec = diff > 0.0f ? powf(nh, p.shininess) : 0.0f;
  return colorPremul * (p.ambient + p.diffuse * diff) + splat3(p.specular * spec * alpha);
}

}  // namespace volcast::core
