// The built-in scenario kinds, one line each: HOMING_KIND(the function in this folder that
// returns the kind's entry). Listing order is the order of `homing run --help` and messages.
HOMING_KIND(ClosedLoopKind)
HOMING_KIND(OpenLoopKind)
HOMING_KIND(TranslationSweepKind)
HOMING_KIND(SequenceKind)
HOMING_KIND(PointApproachKind)
HOMING_KIND(RoverKind)
HOMING_KIND(RoverSlopesKind)
HOMING_KIND(RoverDriveKind)
HOMING_KIND(RoverImagesKind)
HOMING_KIND(VoImagesKind)
HOMING_KIND(NnTrackerKind)
