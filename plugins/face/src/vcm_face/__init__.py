"""vcm-face: 3D heads whose faces follow what their users type."""

__version__ = "0.1.0"

#: Speaking rates (words a minute) and animation sample rates (Hz) a message may be
#: given, with their defaults: the face.heads step and ``vcm face animate`` share them.
WPM_RANGE, DEFAULT_WPM = (60.0, 400.0), 165.0
FPS_RANGE, DEFAULT_FPS = (5.0, 120.0), 30.0
