"""Symbolic derivations (SymPy), and the generated code of every result. Never imports numerics/ or
derivations/.

Folders, from the bottom up; each may import only the ones above it in this list and itself:

* `machinery/`: symbols, provenance (`derived`), LaTeX, code generation and its cache (`codegen`),
  validation, small algebra (trig, expansion, dimensions). Knows no model and no derivation.
* `models/planar.py`: the model type, `PlanarModel`.
* `steps/`: the pipeline, one step per module (symmetry, circular, linearize, corotating, hill, roots,
  tones, energy). Each is a function of a model and never asks which model it has.
* `paper/`: the paper's own derivations: Eq. (2) -> (3) (`dimensionless`), the appendix (`propulsion`),
  the one-bounce and path-memory models, Gamma -> oo (`reduced`), the printed values (`printed`).
* `models/builtin/`: the built-in models, one file each; `models/__init__` finds them by file.
* The front doors, at this level: `compiled` (a model's generated code, through the one cache of
  machinery.codegen, keyed by the model's content, the step and the toolkit version) and `registry`
  (every derivation by name, run on the paper's model).
"""
