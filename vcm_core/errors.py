"""Error types shared by the core and plugins."""

from __future__ import annotations


class VcmError(Exception):
    """Base class of every error vcm reports to a user without a traceback."""


class PluginError(VcmError):
    """A plugin broke the contract: a duplicate component name, a malformed schema."""


class LocationError(VcmError):
    """A place in a recipe could not be resolved (an unknown postcode, say)."""


class InputError(VcmError):
    """An input file is missing, truncated or corrupt; the message names the file."""


class StepError(VcmError):
    """A recipe step failed while running; the message names the step."""
