"""The paper's own derivations: Eq. (2) -> (3) (`dimensionless`), the appendix's propulsion force
(`propulsion`), the untruncated one-bounce model (`onebounce`), the path-memory model (`pathmemory`), the
Gamma -> oo reduced dynamics (`reduced`), and the paper's printed values (`printed`).

May import: theory.machinery, theory.models.planar, theory.steps and this folder; never theory.models'
built-ins (which are built from these derivations), theory.compiled, or anything outside theory/.
"""
