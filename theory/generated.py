"""The generated callables of the numeric commands, each a cached recipe (theory.codegen).

Importing this module costs nothing: SymPy and the derivations are imported inside the builders,
which run only when a recipe is not in the cache (or the cache is off). A warm `floquet`, `tones`,
`transient`, `spectrum`, `orbit` or `analyze` therefore runs without SymPy. Each recipe names what
it generates; its content key is the srepr of the expressions (theory.codegen).

Conventions are those of the derivations the recipes come from (theory.roots, theory.tones,
theory.linearize, the models): the paper's model in the units of Eq. (3).
"""
from __future__ import annotations

import math

from rayleigh_walker.theory.machinery.codegen import generate

PAPER = "rayleigh"


def precision_for(g, base: int = 30) -> int:
    """mpmath digits for the Cardano forms at parameter g: they cancel about 2 |log10 g| digits
    (for the paper's model Re lambda_+- ~ -1/(2 Gamma) from terms of order Gamma; lambda_f ~ -Gamma)."""
    return base + 3 * int(math.ceil(abs(math.log10(float(g)))))


def _paper():
    from rayleigh_walker.theory.models import get
    return get(PAPER)


def paper_modes() -> tuple:
    """The paper's mode names, in the order of theory.roots.GENERIC (fast, neutral, slow+, slow-)."""
    def build():
        from rayleigh_walker.theory.steps import roots
        return {"payload": [roots.names(_paper())[g] for g in roots.GENERIC]}
    return tuple(generate("paper/modes", build)["payload"])


def paper_exponents(backend: str):
    """Gamma -> {mode: mu}: the exact Floquet exponents of the paper's model (Cardano), numpy or mpmath."""
    if backend not in ("numpy", "mpmath"):
        raise ValueError(f"backend={backend!r}: allowed are 'numpy' and 'mpmath'")

    def build():
        from rayleigh_walker.theory.steps import roots
        from rayleigh_walker.theory.machinery import symbols as S
        ex = roots.exponents(_paper())
        modes = list(ex)
        return {"functions": [((S.Gamma,), [ex[m] for m in modes], backend, False)], "payload": modes}
    rec = generate(f"paper/exponents/{backend}", build)
    (fn,), modes = rec["functions"], rec["payload"]
    if backend == "numpy":
        import numpy as np

        def f(g):
            g = np.asarray(g, dtype=complex)
            return {m: np.asarray(v, dtype=complex) * np.ones_like(g) for m, v in zip(modes, fn(g))}
        return f
    import mpmath

    def f(g, dps: int | None = None):
        with mpmath.workdps(dps or precision_for(g)):
            return {m: mpmath.mpc(v) for m, v in zip(modes, fn(mpmath.mpf(g)))}
    return f


def paper_x_frequencies(backend: str = "numpy"):
    """Gamma -> {mode: frequency of x(t)}, |1 + Im lambda| (theory.roots.x_frequencies of the paper's model)."""
    def build():
        import sympy as sp

        from rayleigh_walker.theory.machinery import symbols as S
        from rayleigh_walker.theory.steps.roots import cardano, names
        nm = names(_paper())
        c = cardano(_paper())
        lams = {"real": c["real"], "rotation": sp.Integer(0), "pair+": c["pair+"], "pair-": c["pair-"]}
        return {"functions": [((S.Gamma,), [sp.Abs(1 + sp.im(l)) for l in lams.values()], backend, False)],
                "payload": [nm[g] for g in lams]}
    rec = generate(f"paper/x-frequencies/{backend}", build)
    (fn,), modes = rec["functions"], rec["payload"]
    return lambda g: dict(zip(modes, fn(g)))


def paper_trace_integral():
    """Gamma -> int_0^pi tr A dt (Liouville), theory.linearize.trace_integral of the paper's model."""
    def build():
        from rayleigh_walker.theory.steps import linearize
        from rayleigh_walker.theory.machinery import symbols as S
        return {"functions": [((S.Gamma,), linearize.trace_integral(_paper()), "math", False)]}
    return generate("paper/trace-integral", build)["functions"][0]


def paper_matrix():
    """(t, Gamma) -> A(t) (numpy array (..., 4, 4)) of the paper's model on its orbit R = Omega = 1."""
    def build():
        from rayleigh_walker.theory.steps import linearize
        from rayleigh_walker.theory.machinery import symbols as S
        J = linearize.jacobian(_paper(), 1, reduce=False).subs({S.R: 1, S.Omega: 1})
        order = (0, 2, 1, 3)
        rows = [J[i, j] for i in (0, 1) for j in order]
        return {"functions": [((S.tau, S.Gamma), rows, ["numpy", "scipy"], True)]}
    fn = generate("paper/floquet-matrix/numpy", build)["functions"][0]
    import numpy as np

    def A(t, g):
        t = np.asarray(t, float)
        out = np.zeros(t.shape + (4, 4))
        out[..., 0, 1] = out[..., 2, 3] = 1.0
        vals = fn(t, g)
        for k, v in enumerate(vals):
            out[..., 1 if k < 4 else 3, k % 4] = v
        return out
    return A


def model_rhs(name: str, backend: str):
    """(x, y, v_x, v_y, [x_d, y_d,] *parameters) -> 4 derivatives of the built-in model `name`."""
    mods = {"numpy": ["numpy", "scipy"], "math": ["math", "scipy"], "mpmath": "mpmath"}.get(backend)
    if mods is None:
        raise ValueError(f"backend={backend!r}: allowed: 'numpy', 'math', 'mpmath'")

    def build():
        from rayleigh_walker.theory.models import get
        m = get(name)
        return {"functions": [(m.state + (m.delayed or ()) + m.symbols, list(m.rhs()), mods, True)],
                "payload": [s.name for s in m.symbols]}
    return generate(f"model/{name}/rhs/{backend}", build)["functions"][0]


def paper_tones(N: int, backend: str):
    """Gamma -> [{order, combination, origin, frequency, decay, rotation}] of the paper's model to order N
    (theory.tones.lambdified_tones): the table as data, the Cardano roots and the tone rule as code."""
    if backend not in ("numpy", "mpmath"):
        raise ValueError(f"backend={backend!r}: allowed are 'numpy' and 'mpmath'")

    def build():
        from rayleigh_walker.theory.steps import tones
        rows, roots_fn, fns, spec = tones.tone_recipe(_paper(), N, backend)
        return {"functions": spec, "payload": [{"order": r["order"], "combination": list(r["combination"]),
                                                "origin": r["origin"], "rotation": r["rotation"]} for r in rows]}
    rec = generate(f"paper/tones/{N}/{backend}", build)
    roots_fn, fns = rec["functions"]
    rows = [{**r, "combination": tuple(r["combination"])} for r in rec["payload"]]
    return tone_evaluator(rows, roots_fn, fns, backend)


def tone_evaluator(rows, roots_fn, fns, backend: str):
    """The evaluator of a tone table: parameter -> rows with frequency and decay, sorted."""
    if backend == "mpmath":
        import mpmath
    else:
        import numpy as np

    def f(g):
        if backend == "mpmath":
            with mpmath.workdps(max(mpmath.mp.dps, precision_for(g))):
                lams = [mpmath.mpc(v) for v in roots_fn(mpmath.mpf(g))]
                vals = fns(*lams)
        else:
            lams = [complex(v) for v in roots_fn(complex(g))]
            vals = fns(*lams)
        out = []
        for r, (fr, de) in zip(rows, vals):
            if backend == "numpy":
                fr, de = float(np.real(fr)), float(np.real(de))
            else:
                fr, de = mpmath.mpf(mpmath.re(fr)), mpmath.mpf(mpmath.re(de))
            out.append({"order": r["order"], "combination": r["combination"], "origin": r["origin"],
                        "frequency": fr, "decay": de, "rotation": r["rotation"]})
        out.sort(key=lambda d: (d["order"], float(d["frequency"]), float(d["decay"])))
        return out
    return f


# --- the appendix and the one-bounce model (SI units) ------------------------------------------------

def appendix_gamma0():
    """(Ch_0, k_F, T_F, mu_0) -> gamma_0 = Ch_0 k_F^2 T_F/2 - mu_0 (the derived appendix form, C h_0 = Ch_0)."""
    def build():
        from rayleigh_walker.theory.paper import onebounce as ob
        from rayleigh_walker.theory.machinery import symbols as S
        from rayleigh_walker.theory.paper.propulsion import derive
        g0 = derive()["gamma0"].rhs.subs(S.C, ob.Ch_0 / S.h_0)
        return {"functions": [((ob.Ch_0, S.k_F, S.T_F, S.mu_0), g0, "math", False)]}
    return generate("appendix/gamma0/math", build)["functions"][0]


def appendix_free_speed():
    """((V, C, h_0, k_F, T_F, mu_0) -> mu_0 V - C h_0 k_F J_1(k_F T_F V) (mpmath), the untruncated balance;
    (C, h_0, k_F, T_F, mu_0) -> V_0 of the cubic truncation (math))."""
    def build():
        from rayleigh_walker.theory.machinery import symbols as S
        from rayleigh_walker.theory.paper.propulsion import derive
        d = derive()
        exact = d["free-speed-exact"].rhs - d["free-speed-exact"].lhs
        v0 = d["free-speed"].rhs.subs(S.gamma_0, d["gamma0"].rhs)
        args = (S.C, S.h_0, S.k_F, S.T_F, S.mu_0)
        return {"functions": [((S.V,) + args, exact, "mpmath", False), (args, v0, "math", False)]}
    return tuple(generate("appendix/free-speed", build)["functions"])


def exact_free_speed(C: float, h_0: float, k_F: float, T_F: float, mu_0: float, dps: int = 30) -> float:
    """Free-walking speed V > 0 of -mu_0 V + C h_0 k_F J_1(k_F T_F V) = 0 (mpmath findroot).

    A walking state exists only when gamma_0 = C h_0 k_F^2 T_F/2 - mu_0 > 0; otherwise ParameterError.
    The root is the one in (0, j_{1,1}/(k_F T_F))."""
    import mpmath

    from rayleigh_walker.theory.machinery.validation import ParameterError, finite_real
    vals = [finite_real(n, v, positive=True) for n, v in (("C", C), ("h_0", h_0), ("k_F", k_F), ("T_F", T_F),
                                                            ("mu_0", mu_0))]
    g0 = appendix_gamma0()(vals[0] * vals[1], vals[2], vals[3], vals[4])
    if g0 <= 0:
        raise ParameterError(f"mu_0={mu_0!r}: no walking state, gamma_0 = C h_0 k_F^2 T_F/2 - mu_0 = {g0:.3g} "
                             "must be > 0")
    fV, _ = appendix_free_speed()
    vmax = mpmath.besseljzero(1, 1) / (vals[2] * vals[3])
    with mpmath.workdps(dps):
        root = mpmath.findroot(lambda V: fV(V, *vals), (vmax * mpmath.mpf("1e-6"), vmax * (1 - mpmath.mpf("1e-12"))),
                               solver="anderson")
    return float(root)


def truncated_free_speed(C: float, h_0: float, k_F: float, T_F: float, mu_0: float) -> float:
    """V_0 of the cubic truncation, from the derived gamma_0 and V_0 (generated)."""
    return float(appendix_free_speed()[1](C, h_0, k_F, T_F, mu_0))


def onebounce_calibration():
    """((gamma_0, z, k_F, T_F) -> mu_0, -> Ch_0), mpmath: theory.onebounce.calibration."""
    def build():
        from rayleigh_walker.theory.paper import onebounce as ob
        from rayleigh_walker.theory.machinery import symbols as S
        cal = ob.calibration()
        args = (S.gamma_0, S.z, S.k_F, S.T_F)
        return {"functions": [(args, cal[S.mu_0], "mpmath", False), (args, cal[ob.Ch_0], "mpmath", False)]}
    return tuple(generate("onebounce/calibration/mpmath", build)["functions"])


def onebounce_orbit_functions():
    """((Omega, *params) -> kappa(Omega), (R, Omega, *params) -> tangential residual), mpmath: the derived
    frequency relation and radius equation (theory.onebounce.orbit_relations), params (m, mu_0, Ch_0, k_F, T_F,
    kappa)."""
    def build():
        from rayleigh_walker.theory.paper import onebounce as ob
        _, freq, radius = ob.orbit_relations()
        return {"functions": [((ob.Omega,) + ob.PARAMS, freq.rhs, "mpmath", False),
                              ((ob.R, ob.Omega) + ob.PARAMS, radius.lhs - radius.rhs, "mpmath", False)]}
    return tuple(generate("onebounce/orbit-functions/mpmath", build)["functions"])


def corotating_matrices(name: str, backend: str, sense: int = 1):
    """(R, Omega, *parameters) -> (A_0, A_d) nested lists of the built-in model `name` (theory.corotating)."""
    mods = "mpmath" if backend == "mpmath" else ["numpy", "scipy"]

    def build():
        from rayleigh_walker.theory.steps.corotating import matrices
        from rayleigh_walker.theory.models import get
        from rayleigh_walker.theory.machinery import symbols as S
        m = get(name)
        A0, Ad, _, _ = matrices(m, sense, closed=False)
        args = (S.R, S.Omega) + m.symbols
        return {"functions": [(args, A0.tolist(), mods, True), (args, Ad.tolist(), mods, True)]}
    return tuple(generate(f"model/{name}/corotating/{sense}/{backend}", build)["functions"])


def onebounce_prefactor():
    """(nu, eps) -> a from the short-memory series (numpy), theory.onebounce.short_memory_prefactor."""
    def build():
        from rayleigh_walker.theory.paper import onebounce as ob
        from rayleigh_walker.theory.machinery import symbols as S
        _, series = ob.short_memory_prefactor()
        return {"functions": [((ob.nu, S.eps), series, "numpy", False)]}
    return generate("onebounce/prefactor/numpy", build)["functions"][0]


def paper_cubic():
    """(Gamma -> [coefficients of Q, highest first], Gamma -> [Routh-Hurwitz quantities, each > 0 when stable])
    of the paper's model (theory.roots), math back end."""
    def build():
        from rayleigh_walker.theory.steps import roots
        from rayleigh_walker.theory.machinery import symbols as S
        Q = roots.factored(_paper())
        conds, _ = roots.routh_hurwitz(_paper())
        return {"functions": [((S.Gamma,), [Q.coeff_monomial(S.lam**k) for k in (3, 2, 1, 0)], "math", False),
                              ((S.Gamma,), list(conds.values()), "math", False)]}
    return tuple(generate("paper/cubic/math", build)["functions"])


def pathmemory():
    """The generated code of the path-memory model (theory.pathmemory), numpy back end with scipy's Bessel
    functions, as a dict of callables; parameters in the order of theory.pathmemory.PARAMS (m, D, A, k_F, T_F,
    Me, kappa, g). Integrands come without their weight exp(-sigma/T_M) (numerics.pathmemory applies it).

    groups(*p) -> (kappa_M, beta, chi); free_u(beta) -> u; threshold(*p) -> Me_W;
    calibration(m, k_F, T_F, Me, V_0, T_V, g) -> (D, A);
    orbit(sigma, R, Omega, *p) -> (radial force integrand, J_0 of the tangential J_0 form);
    local(R, Omega, *p) -> (L_0 entries, L_1 entries); kernels(sigma, R, Omega, *p) -> (B_0 entries, M_d entries);
    memory(dx, dy, *p) -> b; reduction(*p) -> (gamma_0, V_0, m_a, T_V, omega_M);
    prefactor(u, beta) -> (rho_0, rho_2, delta_u)."""
    def build():
        import sympy as sp
        from rayleigh_walker.theory.paper import pathmemory as pm
        from rayleigh_walker.theory.machinery import symbols as S
        P = pm.PARAMS
        gv = pm.group_values()
        cal = pm.calibration()
        (_, _, (fr, _)) = pm._orbit_trace()
        arg = 2 * S.k_F * S.R * sp.sin(S.Omega * pm.sigma / 2)
        w = pm.weight()
        L0, L1, B0, Md = pm.corotating_kernels()
        dx, dy = sp.symbols("d_x d_y", real=True)
        b = pm.memory_kernel().subs({pm.xs: pm.x - dx, pm.ys: pm.y - dy}, simultaneous=True).applyfunc(sp.simplify)
        red = pm.rayleigh_reduction()
        rho0, rho2, du = pm.prefactor_series()
        np_ = ["numpy", "scipy"]
        fns = [
            (P, [gv[pm.kappa_M], gv[pm.beta], gv[pm.chi]], np_, False),
            ((pm.beta,), sp.sqrt(2 * pm.beta - 1 - sp.sqrt(1 + 4 * pm.beta)) / sp.sqrt(2), np_, False),
            (P, pm.walking_threshold().equation.rhs, np_, False),
            ((S.m, S.k_F, S.T_F, pm.Me, pm.V_cal, pm.T_V_cal, pm.g), [cal[pm.D], cal[pm.A]], np_, False),
            ((pm.sigma, S.R, S.Omega) + P, [sp.simplify(fr / w), sp.besselj(0, arg)], np_, True),
            ((S.R, S.Omega) + P, [list(L0), list(L1)], np_, False),
            ((pm.sigma, S.R, S.Omega) + P, [list(B0), list(Md)], np_, True),
            ((dx, dy) + P, list(b), np_, True),
            (P, [red["gamma_0"], red["V_0"], red["m_a"], red["T_V"], red["omega_M"]], np_, False),
            ((pm.u, pm.beta), [rho0, rho2, du], np_, True),
        ]
        defaults = {str(k): float(v) for k, v in pm.model().parameters.items()}
        return {"functions": fns, "payload": {"defaults": defaults}}
    names = ("groups", "free_u", "threshold", "calibration", "orbit", "local", "kernels", "memory", "reduction",
             "prefactor")
    rec = generate("pathmemory/functions/numpy", build)
    return {**dict(zip(names, rec["functions"])), "defaults": rec["payload"]["defaults"]}
