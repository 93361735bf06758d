"""The machinery of the derivations: symbols with the paper's names, provenance (`derived`), LaTeX, code
generation and its on-disk cache (`codegen`), validation of user input, small exact algebra (`trig`,
`expansion`, `dimensions`).

May import: this folder only. It knows no model, no pipeline step and no derivation: the recipes of generated
code belong to the modules that own the expressions.
"""
