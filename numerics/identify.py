"""Identification of measured tones with predicted families.

A measured tone (frequency f +- df, decay d +- dd) is matched to the predicted tone whose
frequency is nearest, if the distance is within max(n_sigma * df, rel_tol * max(f_pred, 1));
otherwise it is 'unidentified'. Decay rates of the predictions are linear (small-amplitude)
rates; a large transient shifts them, so they only break ties. Frequencies are positive, in units
of the orbital angular frequency.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Identified:
    frequency: float
    decay: float
    amplitude: float
    phase: float
    frequency_err: float
    decay_err: float
    identified_as: str | None
    predicted_frequency: float | None
    predicted_decay: float | None

    def as_json(self) -> dict:
        return {"frequency": self.frequency, "decay": self.decay, "amplitude": self.amplitude, "phase": self.phase,
                "frequency_err": self.frequency_err, "decay_err": self.decay_err,
                "identified_as": self.identified_as, "predicted_frequency": self.predicted_frequency,
                "predicted_decay": self.predicted_decay}


def identify(tones, predicted, rel_tol: float = 0.01, n_sigma: float = 3.0) -> list[Identified]:
    """tones: objects with frequency, decay, amplitude, phase, frequency_err, decay_err;
    predicted: dicts with 'frequency', 'decay', 'origin'."""
    out = []
    for t in tones:
        best, best_cost = None, None
        tol = max(n_sigma * t.frequency_err, rel_tol * max(t.frequency, 1.0))
        for p in predicted:
            df = abs(t.frequency - p["frequency"])
            if df > tol:
                continue
            cost = df / tol + 1e-3 * abs(t.decay - p["decay"]) / (abs(p["decay"]) + 1e-3)
            if best_cost is None or cost < best_cost:
                best, best_cost = p, cost
        out.append(Identified(float(t.frequency), float(t.decay), float(t.amplitude), float(t.phase),
                              float(t.frequency_err), float(t.decay_err),
                              None if best is None else best["origin"],
                              None if best is None else float(best["frequency"]),
                              None if best is None else float(best["decay"])))
    return out
