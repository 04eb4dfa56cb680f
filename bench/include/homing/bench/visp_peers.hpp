#pragma once
// ViSP's peers for the rover kinds, registered from outside homing's pipeline (the
// app calls this when built with ViSP): peer type "visp_zncc", ViSP's
// vpTemplateTrackerZNCCForwardAdditional with an affine warp on the designation's fixed
// template (the peer of seed 000's affine stage).
namespace homing::bench {

// Registers "visp_zncc" with scenarios::RegisterRoverPeerType. Defaults: ViSP's own
// (no pyramid, 30 iterations, sampling 1); tuned: a two-level pyramid and 100 iterations.
void RegisterVispRoverPeers();

}  // namespace homing::bench
