"""The built-in models, one file each; every file defines MODEL, a `PlanarModel` (see theory.models)."""
