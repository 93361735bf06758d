"""A standalone amsmath document of derived equations; each result writes its own LaTeX."""
from __future__ import annotations

from typing import TYPE_CHECKING, Iterable

if TYPE_CHECKING:                  # anything with label, paper and latex() will do: this module needs no SymPy
    from rayleigh_walker.theory.machinery.derived import Derived

HEAD = r"""\documentclass[10pt]{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage{amsmath,amssymb}
\allowdisplaybreaks
\begin{document}
"""

PAPER_INTRO = r"""Labousse \& Perrard, \emph{Non-Hamiltonian features of a classical pilot-wave dynamics},
Phys.\ Rev.\ E (2014). Every equation below was produced by SymPy from its premises;
dimensionless units of Eq.~(3): time in $1/\omega$, lengths in $V_0/\omega$, except the
appendix and the one-bounce model, which are in SI units.
"""


def _escape(text: str) -> str:
    for a, b in (("\\", r"\textbackslash{}"), ("&", r"\&"), ("%", r"\%"), ("$", r"\$"), ("#", r"\#"),
                 ("_", r"\_"), ("{", r"\{"), ("}", r"\}"), ("^", r"\^{}"), ("~", r"\~{}")):
        text = text.replace(a, b)
    return text


def fragment(d: "Derived") -> str:
    """One labelled equation with its paper reference."""
    return (f"\\paragraph{{{_escape(d.label)}}} {_escape(d.paper)}\n"
            f"\\begin{{equation}}\\label{{eq:{_escape(d.label).replace(' ', '-')}}}\n{d.latex()}\n"
            f"\\end{{equation}}\n")


def document(results: Iterable["Derived"], title: str = "rayleigh-walker: derived equations",
             intro: str = PAPER_INTRO) -> str:
    body = "\n".join(fragment(d) for d in results)
    return HEAD + f"\\section*{{{_escape(title)}}}\n" + (intro if intro == PAPER_INTRO else _escape(intro)) + \
        "\n" + body + "\n\\end{document}\n"
