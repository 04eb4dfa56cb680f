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
// Each octave's amplitude against the next coarser one, and the octaves the renderer
// sums: 9 from the 16 cm cell of regolith end at 0.6 mm, finer than a navcam pixel sees
// at 2 m (1.5 mm), with a gain of 0.7 (amplitude ~ cell^0.5) so a rock still shows grain
// inside a 21-px template there (0.6 and 7 octaves left it smooth: the template's
// content was mostly shading, and NCC slid along it).
inline constexpr float kFbmGain = 0.7f;
inline constexpr int kFbmOctaves = 9;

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

// Value noise and its gradient (per lattice unit) from the same 8 corners: bump
// mapping costs no extra lookups.
struct NoiseSample {
  float value = 0.0f;
  Eigen::Vector3f gradient = Eigen::Vector3f::Zero();
};
inline NoiseSample ValueNoiseWithGradient(const Eigen::Vector3f& p, int channel) {
  const Eigen::Vector3f f = p.array().floor();
  const Eigen::Vector3f t = p - f;
  const Eigen::Vector3f s = t.array() * t.array() * (3.0f - 2.0f * t.array());
  const Eigen::Vector3f ds = 6.0f * t.array() * (1.0f - t.array());
  const int x = int(f.x()), y = int(f.y()), z = int(f.z()) + 1013 * channel;
  float c[8];
  for (int k = 0; k < 8; ++k) c[k] = HashUnit(x + (k & 1), y + ((k >> 1) & 1), z + ((k >> 2) & 1));
  auto lerp = [](float a, float b, float u) { return a + (b - a) * u; };
  const float x00 = lerp(c[0], c[1], s.x()), x10 = lerp(c[2], c[3], s.x());
  const float x01 = lerp(c[4], c[5], s.x()), x11 = lerp(c[6], c[7], s.x());
  const float y0 = lerp(x00, x10, s.y()), y1 = lerp(x01, x11, s.y());
  NoiseSample n;
  n.value = lerp(y0, y1, s.z());
  const float dx0 = lerp(c[1] - c[0], c[3] - c[2], s.y()), dx1 = lerp(c[5] - c[4], c[7] - c[6], s.y());
  n.gradient.x() = ds.x() * lerp(dx0, dx1, s.z());
  n.gradient.y() = ds.y() * lerp(x10 - x00, x11 - x01, s.z());
  n.gradient.z() = ds.z() * (y1 - y0);
  return n;
}

// Sum of `octaves` value-noise octaves in about [-1, 1] (the reference Fbm16 equals): the coarsest of cell cell_m,
// each next one half the cell and kFbmGain the amplitude; and the slope of the height field
// sum(amp cell noise(p / cell)), for relief. Octaves finer than twice the pixel
// footprint (the surface size one pixel sees) fade out, so a distant surface shows the
// average of its fine texture instead of aliasing sparkle.
inline NoiseSample Fbm(const Eigen::Vector3f& p, float cell_m, int octaves, float footprint_m, int channel) {
  NoiseSample sum;
  float amp = 1.0f, cell = cell_m, full = 0.0f;
  for (int k = 0; k < octaves; ++k) full += amp, amp *= kFbmGain;  // every octave's amplitude, faded or not
  amp = 1.0f;
  for (int k = 0; k < octaves; ++k) {
    const float fade = Smoothstep(1.0f, 2.0f, cell / std::max(footprint_m, 1e-9f));
    if (fade <= 0.0f) break;  // every finer octave fades too
    const NoiseSample n = ValueNoiseWithGradient(p / cell, channel + 31 * k);
    sum.value += amp * fade * n.value;
    sum.gradient += amp * fade * n.gradient;
    amp *= kFbmGain;
    cell *= 0.5f;
  }
  sum.value /= full;
  sum.gradient /= full;
  return sum;
}

// Fbm for a packet of 16 surface points at once, each with its own cell, footprint and
// channel (a packet may mix terrain and rock): the renderer's texture cost. Lane i is
// bit-for-bit Fbm(p_i, cell_i, octaves, footprint_i, channel_i) (tested), so images do
// not change with the instruction set; lanes the caller does not use should hold 0.
struct NoiseQuery16 {
  float x[16] = {}, y[16] = {}, z[16] = {};
  float cell_m[16] = {}, footprint_m[16] = {};
  int channel[16] = {};
};
struct NoisePacket16 {
  float value[16], gx[16], gy[16], gz[16];
};
void Fbm16(const NoiseQuery16& q, int octaves, NoisePacket16& out);

}  // namespace homing::sim
