"""The paper's symbols, declared once with their assumptions.

Dimensional quantities (SI): t, omega, T_V, V_0, V, k_F, T_F, h_0, C, mu_0, gamma_0, m, kappa.
Dimensionless quantities (the paper's Eq. (3)): tau (time in 1/omega), x, y (lengths in
V_0/omega), Gamma = 1/(omega T_V), eps (perturbation bookkeeping), mu and lam (Floquet).
"""
import sympy as sp

# dimensional
t = sp.Symbol("t", real=True)
omega = sp.Symbol("omega", positive=True)
T_V = sp.Symbol("T_V", positive=True)
V_0 = sp.Symbol("V_0", positive=True)
V = sp.Symbol("V", positive=True)          # speed |V|
k_F = sp.Symbol("k_F", positive=True)
T_F = sp.Symbol("T_F", positive=True)
h_0 = sp.Symbol("h_0", positive=True)
C = sp.Symbol("C", positive=True)
mu_0 = sp.Symbol("mu_0", positive=True)
gamma_0 = sp.Symbol("gamma_0", positive=True)
m = sp.Symbol("m", positive=True)
kappa = sp.Symbol("kappa", positive=True)

# dimensionless
Gamma = sp.Symbol("Gamma", positive=True)
tau = sp.Symbol("tau", real=True)
eps = sp.Symbol("epsilon", real=True)
mu = sp.Symbol("mu")                        # Floquet exponent (complex)
lam = sp.Symbol("lambda")                   # exponent in the rotating frame, mu = lam + i
z = sp.Symbol("z", positive=True)           # k_F V T_F, the memory argument of the Bessel force

#: display names for LaTeX (the paper's notation)
LATEX_NAMES = {
    omega: r"\omega", T_V: "T_V", V_0: "V_0", k_F: "k_F", T_F: "T_F", h_0: "h_0",
    mu_0: r"\mu_0", gamma_0: r"\gamma_0", Gamma: r"\Gamma", eps: r"\epsilon",
    kappa: r"\kappa", tau: "t", mu: r"\mu", lam: r"\lambda",
}

# forces (magnitudes along V/|V|) and the wave field
F_wave = sp.Symbol("F_wave", real=True)
F_p = sp.Symbol("F_p", real=True)
h = sp.Symbol("h", real=True)
LATEX_NAMES.update({F_wave: r"F_{\mathrm{wave}}", F_p: "F_p"})

# the pipeline's generic symbols (any model): a circular orbit of radius R, speed V and orbital
# frequency Omega = V/R; the perturbation (x_1, y_1) of the linearisation; roots s of the
# co-rotating linearisation (s = lam for the paper's model)
R = sp.Symbol("R", positive=True)
Omega = sp.Symbol("Omega", positive=True)
x1 = sp.Function("x_1")
y1 = sp.Function("y_1")
LATEX_NAMES.update({Omega: r"\Omega"})
