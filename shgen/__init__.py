"""shgen: bake spherical-harmonic lighting from environment maps into shader snippets."""

__version__ = "0.1.0"
