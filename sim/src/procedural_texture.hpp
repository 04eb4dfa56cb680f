#pragma once
// Deterministic procedural noise for the renderer (private to sim/): hashed value noise
// on an integer lattice, and its multi-octave sum (fBm) prefiltered by the pixel's
// footprint, for surfaces whose texture must not alias at range (terrain, rock).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace homing::sim {

inline std::uint32_t Hash(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^
                    static_cast<std::uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  return h ^ (h >> 15);
}
inline float HashUnit(int x, int y, int z) { return (Hash(x, y, z) & 0xFFFFFF) / float(0x800000) - 1.0f; }

// Smooth value noise in [-1, 1] on an integer lattice.
inline float ValueNoise(const Eigen::Vector3f& p, int channel) {
  const Eigen::Vector3f f = p.array().floor();
  const Eigen::Vector3f t = p - f;
  const Eigen::Vector3f s = t.array() * t.array() * (3.0f - 2.0f * t.array());
  const int x = int(f.x()), y = int(f.y()), z = int(f.z()) + 1013 * channel;
  float v = 0.0f;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const float w = (dx ? s.x() : 1 - s.x()) * (dy ? s.y() : 1 - s.y()) * (dz ? s.z() : 1 - s.z());
    v += w * HashUnit(x + dx, y + dy, z + dz);
  }
  return v;
}

inline float Smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Sum of `octaves` value-noise octaves in about [-1, 1]: the coarsest of cell cell_m,
// each next one half the cell and 0.6 the amplitude. Octaves finer than twice the
// pixel footprint (the surface size one pixel sees) fade out, so a distant surface
// shows the average of its fine texture instead of aliasing sparkle.
inline float Fbm(const Eigen::Vector3f& p, float cell_m, int octaves, float footprint_m, int channel) {
  float sum = 0.0f, amp = 1.0f, norm = 0.0f, cell = cell_m;
  for (int k = 0; k < octaves; ++k) {
    norm += amp;
    const float fade = Smoothstep(1.0f, 2.0f, cell / std::max(footprint_m, 1e-9f));
    if (fade > 0.0f) sum += amp * fade * ValueNoise(p / cell, channel + 31 * k);
    amp *= 0.6f;
    cell *= 0.5f;
  }
  return sum / norm;
}

}  // namespace homing::sim
