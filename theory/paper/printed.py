"""The paper's printed values, each defined once: the value as printed, its stated uncertainty, where.

Labousse & Perrard, *Non-Hamiltonian features of a classical pilot-wave dynamics*, PRE 2014.
Every number that the ledger, the figures, the tests or the CLI defaults take from the paper comes
from here; no other module types one of them.

A `Printed` keeps the digits as printed (`text`), so that its precision is known: where the paper
states an uncertainty (`uncertainty`, in the printed unit) that is the tolerance; where it states
none, the tolerance is half a unit in the last printed digit (`half_unit`). `si` converts to SI with
`scale`. The verdict policy (`rayleigh_walker.derivations.ledger.verdicts`) uses `tolerance`.
"""
from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal


@dataclass(frozen=True)
class Printed:
    """One number as the paper prints it."""

    text: str                       # the digits as printed, e.g. "1.75"
    quantity: str                   # what it is
    where: str                      # equation, section or figure
    unit: str = ""                  # the printed unit ("" for dimensionless)
    uncertainty: float | None = None   # the stated +- (printed unit), if the paper gives one
    scale: float = 1.0              # printed unit -> SI
    note: str = ""

    @property
    def value(self) -> float:
        """The value in the printed unit."""
        return float(self.text)

    @property
    def si(self) -> float:
        return self.value * self.scale

    @property
    def half_unit(self) -> float:
        """Half a unit in the last printed digit (printed unit): 1.75 -> 0.005, 25.5 -> 0.05, 7 -> 0.5."""
        exponent = Decimal(self.text).as_tuple().exponent
        return 0.5 * 10.0 ** exponent

    @property
    def tolerance(self) -> float:
        """The stated uncertainty if there is one, else half a unit in the last digit (printed unit)."""
        return self.uncertainty if self.uncertainty is not None else self.half_unit

    @property
    def tolerance_reason(self) -> str:
        if self.uncertainty is not None:
            return f"stated uncertainty +- {self.uncertainty:g}{' ' + self.unit if self.unit else ''} ({self.where})"
        return f"half a unit in the last printed digit of {self.text} ({self.where})"

    def __str__(self) -> str:
        pm = f" +- {self.uncertainty:g}" if self.uncertainty is not None else ""
        return f"{self.text}{pm}{' ' + self.unit if self.unit else ''}"


# --- Sec. II A: the experiment ------------------------------------------------------------------
BATH_FREQUENCY = Printed("80", "bath forcing frequency f_0", "Sec. II A, Fig. 1", "Hz")
FARADAY_THRESHOLD = Printed("4.5", "Faraday threshold gamma_F", "Sec. II A", "g", uncertainty=0.1)
T_F = Printed("0.025", "Faraday period T_F", "Sec. II A (1/40 s in Sec. III A)", "s")
LAMBDA_F = Printed("4.75", "Faraday wavelength lambda_F", "Sec. II A", "mm", scale=1e-3)
MEMORY = Printed("7", "memory parameter M = tau/T_F of the experiments", "Sec. II A")
WALKING_THRESHOLD_MEMORY = Printed("3", "memory M of the walking (pitchfork) bifurcation", "Sec. II A")
DROP_DIAMETER = Printed("600", "drop diameter D", "Sec. II A", "um", uncertainty=50, scale=1e-6)
SPEED_MIN = Printed("5", "lowest free speed V_0 of the drops", "Sec. II A", "mm/s", scale=1e-3)
SPEED_MAX = Printed("15", "highest free speed V_0 of the drops", "Sec. II A", "mm/s", scale=1e-3)

# --- Sec. II B, II C: orbits and transients -----------------------------------------------------
DROP_SPEED = Printed("10", "free speed V of the first drop of Fig. 2(c)", "Fig. 2(c)", "mm/s", scale=1e-3)
DROP_SPEED_2 = Printed("8", "free speed V of the second drop of Fig. 2(c)", "Fig. 2(c)", "mm/s", scale=1e-3)
PREFACTOR_A = Printed("1.2", "orbit prefactor a = (R/lambda_F)/Lambda", "Sec. II B", uncertainty=0.05)
R_1 = Printed("0.4", "final radius R_1 of the small-orbit transients", "Fig. 3(b)", "mm", scale=1e-3)
R_2 = Printed("4.8", "final radius R_2 of the large-orbit transients", "Fig. 3(c)", "mm", scale=1e-3)
SWITCH_PERIOD = Printed("10", "time between two switches of the magnetic force", "Sec. II C, Fig. 3", "s")

# --- Sec. III A, III B: the model and its validation ----------------------------------------------
SPEED_FLUCTUATION = Printed("20", "largest speed fluctuation for which the friction laws agree", "Sec. III A", "%",
                            scale=1e-2)
LARGE_FLUCTUATION = Printed("50", "speed fluctuations of highly disordered trajectories", "Sec. III A", "%",
                            scale=1e-2)
T_R_MIN = Printed("1", "lower bound of the orbital period T_R", "Sec. III A", "s")
GAMMA_EXPERIMENT = Printed("25.5", "Gamma of the experimental transients", "Fig. 2(b), Sec. III B")
T_V = Printed("0.14", "speed relaxation time T_V (best match to Fig. 4)", "Sec. III B", "s", uncertainty=0.01,
              note="the caption of Fig. 4 prints 0.14 +- 0.08 s (T_V_FIG4)")
T_V_FIG4 = Printed("0.14", "speed relaxation time T_V as the caption of Fig. 4 prints it", "Fig. 4", "s",
                   uncertainty=0.08, note="the text of Sec. III B prints 0.14 +- 0.01 s (T_V)")
INVERSE_OMEGA_M = Printed("0.25", "1/omega_m of the fastest convergence", "Sec. III B", "s/rad")
GAMMA_M = Printed("1.75", "Gamma_m of the fastest convergence", "Sec. III B, Fig. 4")

# --- Sec. III C: Fig. 5 -------------------------------------------------------------------------
GAMMA_FIG5_LARGE = Printed("70", "large Gamma of the energy paths", "Fig. 5(b,c)")
GAMMA_FIG5_SMALL = Printed("0.1", "small Gamma of the energy paths", "Fig. 5(b,c)")

# --- Sec. III D: tones --------------------------------------------------------------------------
F2_PLUS = Printed("3.73", "higher-order frequency f_2^+ (units of f_0)", "Sec. III D, Fig. 6(b)", uncertainty=0.02)
F3_PLUS = Printed("5", "higher-order frequency f_3^+ (units of f_0)", "Sec. III D, Fig. 6(b)", uncertainty=0.02)


def all_printed() -> dict[str, Printed]:
    """Every printed value of this module, by name."""
    return {k: v for k, v in globals().items() if isinstance(v, Printed)}


# --- what the paper does not print, and the toolkit assumes ---------------------------------------
#: drop density [kg/m^3] (20 cSt silicone oil): the paper gives the viscosity only. Orbit radii,
#: frequencies and prefactors of the one-bounce model do not depend on it (only forces scale with m).
ASSUMED_DENSITY = 950.0


# --- printed forms of the paper's model (SymPy, built on first use) ----------------------------------

class _Forms(dict):
    """label -> printed form, built on first access so that importing this module costs nothing."""

    def __init__(self, build):
        super().__init__()
        self._build = build

    def _fill(self):
        if not super().__len__():
            self.update(self._build())

    def __getitem__(self, k):
        self._fill()
        return super().__getitem__(k)

    def get(self, k, default=None):
        self._fill()
        return super().get(k, default)

    def __contains__(self, k):
        self._fill()
        return super().__contains__(k)

    def __iter__(self):
        self._fill()
        return super().__iter__()

    def __len__(self):
        self._fill()
        return super().__len__()

    def __bool__(self):
        return True


def _rayleigh_forms() -> dict:
    import sympy as sp

    from rayleigh_walker.theory.machinery import symbols as S
    tau, G = S.tau, S.Gamma
    x1, y1 = S.x1(tau), S.y1(tau)
    xd, yd = x1.diff(tau), y1.diff(tau)
    return {
        # Sec. II B, III C: the circle r = 1, |v| = 1, both senses (R = V_0/omega in SI)
        "circular-orbit": {"radius": 1, "speed": 1},
        # Sec. III C
        "energy-balance": G * sp.Symbol("v", nonnegative=True) ** 2 * (1 - sp.Symbol("v", nonnegative=True) ** 2),
        # Eq. (5)
        "linearized-x": sp.Eq(x1.diff(tau, 2) + G * xd + x1, G * (yd * sp.sin(2 * tau) + xd * sp.cos(2 * tau))),
        "linearized-y": sp.Eq(y1.diff(tau, 2) + G * yd + y1, G * (xd * sp.sin(2 * tau) - yd * sp.cos(2 * tau))),
        # Eq. (6), state (x_1, x_1', y_1, y_1')
        "floquet-matrix": sp.Matrix([[0, 1, 0, 0],
                                     [-1, -G * (1 - sp.cos(2 * tau)), 0, G * sp.sin(2 * tau)],
                                     [0, 0, 0, 1],
                                     [0, G * sp.sin(2 * tau), -1, -G * (1 + sp.cos(2 * tau))]]),
        # Sec. III D: 2 pi f_s = 1 + 2 Gamma i, f_0 = 1, f_1^+- = 1 +- sqrt 2, as Gamma -> oo (Fig. 6 caption):
        # mu_s ~ -2 Gamma + i, mu_0 = i, mu ~ +-(sqrt 2 - 1) i (modes fast, neutral, slow+, slow-)
        "floquet-asymptotic": sp.Matrix([-2 * G + sp.I, sp.I, (sp.sqrt(2) - 1) * sp.I, -(sp.sqrt(2) - 1) * sp.I]),
        # Sec. III D: f_n^+ = n + sqrt(n + 1)
        "tones-order-n": sp.Lambda(sp.Symbol("n"), sp.Symbol("n") + sp.sqrt(sp.Symbol("n") + 1)),
        # Sec. III D, Fig. 6(b): the measured f_2^+ and f_3^+ at the experiment's Gamma
        "tones-measured": {"parameter": GAMMA_EXPERIMENT.value, "parameter_text": GAMMA_EXPERIMENT.text,
                           "frequencies": (F2_PLUS.value, F3_PLUS.value)},
        # Sec. III B: Gamma_m (a printed value)
        "gamma-m-linear": sp.Rational(GAMMA_M.text),
    }


RAYLEIGH_FORMS = _Forms(_rayleigh_forms)
