// The built-in modalities, one line each: HOMING_MODALITY(namespace under homing::tracker,
// the function there that returns the modality's registry entry).
HOMING_MODALITY(edge, EdgeModalityEntry)
HOMING_MODALITY(klt, KltModalityEntry)
HOMING_MODALITY(silhouette, SilhouetteModalityEntry)
