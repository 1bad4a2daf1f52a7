"""vcm-environment: the real sun for a scene's place and time, its sky, clouds and fog,
lights at night, named views, and a day's time-lapse."""

__version__ = "0.1.0"
