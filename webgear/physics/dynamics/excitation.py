"""The excitations: mesh stiffness and transmission-error tables, torque fluctuations (seed
Eq. 34-35, corrected ratio) and the period of the combined forcing.

Frequencies (rad/s): mesh w_m = z1 w_in (seed Eq. 14); input fluctuation w_in (Eq. 34);
output fluctuation m b w_out with w_out = w_in z1 / z2 (Eq. 35, b blades, m-th harmonic).
In mesh cycles their periods are z1 and z2 / (m b), so the combined forcing repeats after

    L0 = lcm(1, z1 [if bd1 != 0 or pinion runout], z2 / (m b) [if bd2 != 0], z2 [if gear runout])

mesh cycles (an lcm of fractions), e.g. 425 for the reference design (z 25/34, 4 blades), 850
with a gear runout (one gear revolution is z2 = 34 mesh cycles). That is the
period the Poincare samples must repeat at for steady state and the length of a window that
sees every phase combination once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np


def _lcm_fractions(values: list[Fraction]) -> Fraction:
    num = 1
    den = 0
    for v in values:
        num = num * v.numerator // math.gcd(num, v.numerator)
        den = math.gcd(den, v.denominator)
    return Fraction(num, den)


_WHAT = {"input_torque_fluctuation": "one pinion revolution", "pinion_runout": "one pinion revolution",
         "gear_runout": "one gear revolution"}


@dataclass(frozen=True)
class ForcingPeriod:
    """The period of the combined forcing, L0 mesh cycles, and what makes it up.

    ``parts``: (name, period in mesh cycles) of every periodic excitation besides the mesh cycle
    itself (input_torque_fluctuation, output_torque_fluctuation, pinion_runout, gear_runout);
    ``teeth``: (z1, z2); ``blade_order``: m b of the output fluctuation. L0 is always a whole
    number of mesh cycles: every part is a fraction of whole mesh cycles and the mesh cycle (1)
    is one of the periods, so the lcm's denominator is 1 (the forcing is never incommensurate)."""

    mesh_cycles: int
    parts: tuple[tuple[str, Fraction], ...]
    teeth: tuple[int, int]
    blade_order: int

    def _what(self, name: str) -> str:
        if name == "output_torque_fluctuation":
            return f"blade order {self.blade_order} of one gear revolution"
        return _WHAT[name]

    def text(self) -> str:
        """One line: the period and its parts, e.g. '850 mesh cycles = lcm(1, input torque
        fluctuation 25 (one pinion revolution), ...)'."""
        if not self.parts:
            return "1 mesh cycle (no torque fluctuation or runout)"
        terms = ", ".join(f"{name.replace('_', ' ')} {_fmt(v)} ({self._what(name)})" for name, v in self.parts)
        return f"{self.mesh_cycles} mesh cycles = lcm(1, {terms})"

    def to_dict(self) -> dict:
        """Plain types: mesh_cycles, the teeth, and each part's period in mesh cycles
        (``<part>_mesh_cycles``; a blade order that does not divide z2 gives a fraction)."""
        out: dict = {"mesh_cycles": self.mesh_cycles, "teeth_pinion": self.teeth[0], "teeth_gear": self.teeth[1]}
        for name, v in self.parts:
            out[f"{name}_mesh_cycles"] = int(v) if v.denominator == 1 else float(v)
        out["made_of"] = self.text()
        return out


def _fmt(v: Fraction) -> str:
    return str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}"


def forcing_period(design, operating=None, fluctuations: bool = True) -> ForcingPeriod:
    """L0 of ``design`` at ``operating`` (default: its own operating point; see module docstring):
    the torque fluctuations count when ``fluctuations`` (the model option) and their amplitude is
    not 0."""
    gp = design.gear_pair
    op = operating if operating is not None else design.operating
    z1, z2 = gp.teeth_pinion, gp.teeth_gear
    mb = op.blades * op.blade_harmonic
    parts: list[tuple[str, Fraction]] = []
    if fluctuations and op.input_fluctuation != 0:
        parts.append(("input_torque_fluctuation", Fraction(z1)))
    if fluctuations and op.output_fluctuation != 0:
        parts.append(("output_torque_fluctuation", Fraction(z2, mb)))
    if gp.errors.runout_pinion_m > 0:
        parts.append(("pinion_runout", Fraction(z1)))
    if gp.errors.runout_gear_m > 0:
        parts.append(("gear_runout", Fraction(z2)))
    L0 = _lcm_fractions([Fraction(1)] + [v for _, v in parts])
    return ForcingPeriod(int(L0), tuple(parts), (z1, z2), mb)


def model_forcing_period(model) -> ForcingPeriod:
    """The ``ForcingPeriod`` of a built model (its torque fluctuations as the model has them)."""
    return forcing_period(model.design, model.operating, model.input_fluctuation != 0 or model.output_fluctuation != 0)


def common_period(model, max_cycles: int = 1000) -> int | None:
    """L0 in mesh cycles (``model_forcing_period``), or None above ``max_cycles``."""
    L0 = model_forcing_period(model).mesh_cycles
    return L0 if L0 <= max_cycles else None


def mesh_tables(model, n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (N/m) and TE (m) of both meshes at the 2N + 1 stage points of one mesh period
    (phase j pi / N, j = 0 .. 2N): ktab, etab of shape (2, 2N + 1)."""
    phi = np.arange(2 * n_steps + 1) * (math.pi / n_steps)
    return (np.array([m.stiffness(phi) for m in model.meshes]), np.array([m.te(phi) for m in model.meshes]))


def torque_loads(model) -> tuple[list[tuple[int, float]], list[tuple[int, float, float, float]]]:
    """Mean torques [(dof, N m)] and harmonic loads [(dof, amplitude N m, w rad/s, phase rad)]:
    the model's ``ExternalLoad`` elements and their kernel blocks."""
    mean = [(ld.dof, ld.mean) for ld in model.loads]
    harm = [b for b in (ld.block(model.alias) for ld in model.loads) if b is not None]
    return mean, harm


def input_torque(model, t: np.ndarray) -> np.ndarray:
    """T_in(t), N m (seed Eq. 34)."""
    return model.torque_in_Nm * (1 + model.input_fluctuation * np.sin(model.omega_in_rad_per_s * np.asarray(t)))


def output_torque(model, t: np.ndarray) -> np.ndarray:
    """T_out(t) = T_m1 (z2/z1) (1 + bd2 sin(m b w_out t)), N m (seed Eq. 35 with the ratio that balances)."""
    return model.torque_out_Nm * (1 + model.output_fluctuation * np.sin(model.omega_out_fluct_rad_per_s * np.asarray(t)))
