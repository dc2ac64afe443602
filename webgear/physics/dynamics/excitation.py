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
from fractions import Fraction

import numpy as np



def _lcm_fractions(values: list[Fraction]) -> Fraction:
    num = 1
    den = 0
    for v in values:
        num = num * v.numerator // math.gcd(num, v.numerator)
        den = math.gcd(den, v.denominator)
    return Fraction(num, den)


def common_period(model, max_cycles: int = 1000) -> int | None:
    """L0 in mesh cycles (see module docstring), or None above ``max_cycles`` (the solver's
    ``max_common_period``)."""
    gp = model.design.gear_pair
    op = model.operating
    periods = [Fraction(1)]
    if model.input_fluctuation != 0:
        periods.append(Fraction(gp.teeth_pinion))
    if model.output_fluctuation != 0:
        periods.append(Fraction(gp.teeth_gear, op.blades * op.blade_harmonic))
    if gp.errors.runout_pinion_m > 0:  # one pinion revolution
        periods.append(Fraction(gp.teeth_pinion))
    if gp.errors.runout_gear_m > 0:    # one gear revolution
        periods.append(Fraction(gp.teeth_gear))
    L0 = _lcm_fractions(periods)
    if L0.denominator != 1 or L0.numerator > max_cycles:
        return None
    return int(L0.numerator)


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
