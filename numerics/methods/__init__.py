"""Generic numerical methods: none of them knows a model by name.

May import: theory.machinery, theory.compiled (a model's generated code, given by the caller) and this
folder; never numerics.studies, theory.steps, theory.paper or derivations/.
"""
