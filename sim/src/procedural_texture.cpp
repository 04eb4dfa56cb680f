#include "procedural_texture.hpp"

namespace homing::sim {
namespace {

// floor(v) as an int, for |v| < 2^31, in a form the vectoriser takes (std::floor keeps
// the loop scalar unless traps are waived); equal to int(std::floor(v)).
inline int FloorInt(float v) {
  const int i = int(v);
  return i - int(v < float(i));
}

// One octave for all 16 lanes: ValueNoiseWithGradient's arithmetic, operation for
// operation (this file is built with -ffp-contract=off, so no lane fuses a multiply-add
// the scalar reference does not), laid out so the compiler vectorises across lanes.
// Dispatched at load time to the widest vector unit the machine has (16 lanes in one
// AVX-512 register); the default clone is the baseline x86-64 build.
__attribute__((target_clones("default", "avx2", "avx512f"))) void AddOctave16(const NoiseQuery16& q,
                                                                              const float (&cell)[16],
                                                                              const float (&weight)[16],
                                                                              int channel_offset, NoisePacket16& out) {
  auto lerp = [](float a, float b, float u) { return a + (b - a) * u; };
#pragma omp simd
  for (int i = 0; i < 16; ++i) {
    const float px = q.x[i] / cell[i], py = q.y[i] / cell[i], pz = q.z[i] / cell[i];
    const int ix = FloorInt(px), iy = FloorInt(py), iz = FloorInt(pz);
    const float tx = px - float(ix), ty = py - float(iy), tz = pz - float(iz);
    const float sx = tx * tx * (3.0f - 2.0f * tx), sy = ty * ty * (3.0f - 2.0f * ty), sz = tz * tz * (3.0f - 2.0f * tz);
    const float dsx = 6.0f * tx * (1.0f - tx), dsy = 6.0f * ty * (1.0f - ty), dsz = 6.0f * tz * (1.0f - tz);
    const int x = ix, y = iy, z = iz + 1013 * (q.channel[i] + channel_offset);
    const float c0 = HashUnit(x, y, z), c1 = HashUnit(x + 1, y, z), c2 = HashUnit(x, y + 1, z),
                c3 = HashUnit(x + 1, y + 1, z), c4 = HashUnit(x, y, z + 1), c5 = HashUnit(x + 1, y, z + 1),
                c6 = HashUnit(x, y + 1, z + 1), c7 = HashUnit(x + 1, y + 1, z + 1);
    const float x00 = lerp(c0, c1, sx), x10 = lerp(c2, c3, sx);
    const float x01 = lerp(c4, c5, sx), x11 = lerp(c6, c7, sx);
    const float y0 = lerp(x00, x10, sy), y1 = lerp(x01, x11, sy);
    const float dx0 = lerp(c1 - c0, c3 - c2, sy), dx1 = lerp(c5 - c4, c7 - c6, sy);
    const float w = weight[i];
    out.value[i] += w * lerp(y0, y1, sz);
    out.gx[i] += w * (dsx * lerp(dx0, dx1, sz));
    out.gy[i] += w * (dsy * lerp(x10 - x00, x11 - x01, sz));
    out.gz[i] += w * (dsz * (y1 - y0));
  }
}

// Each lane's octave weight amp * Smoothstep(1, 2, cell / footprint) (Fbm's fade), and
// the largest of them.
__attribute__((target_clones("default", "avx2", "avx512f"))) float OctaveWeights16(const NoiseQuery16& q,
                                                                                   const float (&cell)[16], float amp,
                                                                                   float (&weight)[16]) {
  float widest = 0.0f;
#pragma omp simd reduction(max : widest)
  for (int i = 0; i < 16; ++i) {
    weight[i] = amp * Smoothstep(1.0f, 2.0f, cell[i] / std::max(q.footprint_m[i], 1e-9f));
    widest = std::max(widest, weight[i]);
  }
  return widest;
}

}  // namespace

void Fbm16(const NoiseQuery16& q, int octaves, NoisePacket16& out) {
  float full = 0.0f, amp = 1.0f;
  for (int k = 0; k < octaves; ++k) full += amp, amp *= kFbmGain;
  float cell[16], weight[16];
  for (int i = 0; i < 16; ++i) {
    cell[i] = q.cell_m[i];
    out.value[i] = out.gx[i] = out.gy[i] = out.gz[i] = 0.0f;
  }
  amp = 1.0f;
  for (int k = 0; k < octaves; ++k) {
    // A lane whose octave has faded adds amp * 0 * noise = 0, as the scalar loop adds
    // nothing once it stops: the packet runs until every lane has faded.
    const bool any = OctaveWeights16(q, cell, amp, weight) > 0.0f;  // amp > 0: positive where it has not faded
    if (!any) break;
    AddOctave16(q, cell, weight, 31 * k, out);
    amp *= kFbmGain;
    for (float& c : cell) c *= 0.5f;
  }
  for (int i = 0; i < 16; ++i) {
    out.value[i] /= full, out.gx[i] /= full, out.gy[i] /= full, out.gz[i] /= full;
  }
}

}  // namespace homing::sim
