// The renderer's 16-lane texture noise (a private sim header, tested white-box) against
// the scalar fBm it replaces: lane for lane, bit for bit, over terrain-sized and
// negative coordinates, mixed cells, footprints that fade every octave or none, and
// lanes left at zero; so images do not depend on the vector unit the machine has.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "procedural_texture.hpp"

namespace homing::sim {
namespace {

TEST(ProceduralTexture, SixteenLaneFbmEqualsTheScalarFbmBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-20.0f, 20.0f), log_footprint(-9.0f, 0.0f);
  const float cells[] = {0.16f, 0.05f, 0.31f};
  int lanes = 0, faded_octaves = 0;
  for (int packet = 0; packet < 4000; ++packet) {
    NoiseQuery16 q;
    const int used = 1 + packet % 16;  // the rest stay zero, as the renderer leaves them
    for (int i = 0; i < used; ++i) {
      q.x[i] = coord(rng), q.y[i] = coord(rng), q.z[i] = 0.1f * coord(rng);
      q.cell_m[i] = cells[(packet + i) % 3];
      q.footprint_m[i] = std::exp(log_footprint(rng));
      q.channel[i] = 97 * ((packet + i) % 5);
    }
    NoisePacket16 out;
    Fbm16(q, kFbmOctaves, out);
    for (int i = 0; i < used; ++i) {
      const NoiseSample ref =
          Fbm(Eigen::Vector3f(q.x[i], q.y[i], q.z[i]), q.cell_m[i], kFbmOctaves, q.footprint_m[i], q.channel[i]);
      ASSERT_EQ(std::bit_cast<std::uint32_t>(out.value[i]), std::bit_cast<std::uint32_t>(ref.value))
          << "packet " << packet << " lane " << i;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(out.gx[i]), std::bit_cast<std::uint32_t>(ref.gradient.x()));
      ASSERT_EQ(std::bit_cast<std::uint32_t>(out.gy[i]), std::bit_cast<std::uint32_t>(ref.gradient.y()));
      ASSERT_EQ(std::bit_cast<std::uint32_t>(out.gz[i]), std::bit_cast<std::uint32_t>(ref.gradient.z()));
      ++lanes;
      faded_octaves += q.cell_m[i] / q.footprint_m[i] < 2.0f * 64.0f;  // the finest octave has faded
    }
  }
  EXPECT_EQ(lanes, 4000 * 17 / 2);
  EXPECT_GT(faded_octaves, lanes / 4);  // the sample covers fading, not only full-detail lanes
  EXPECT_LT(faded_octaves, lanes);
}

}  // namespace
}  // namespace homing::sim
