"""shgen: bake spherical-harmonic lighting from environment maps into shader snippets."""

from shgen.version import __version__

__all__ = ["__version__"]
