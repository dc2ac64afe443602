"""What the seed paper states about each of its studies, as data: the numbers it prints and its
claims, each with the figure or table it belongs to. The paper report (``webgear.reports.paper``) takes
both its text and the seed column of its tables from here, so that the two cannot drift apart.

The seed's parameter tables (Table 1: bearing, Table 2: gear pair) and its Table 3 itself are
lost; every number below is one its text states. Claims are paraphrased, not quoted.
``webgear.physics.dynamics.sweep.SEED_TABLE3`` holds the same Fig. 10 / Table 3 numbers for the CLI;
a test checks that the two agree.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Claim:
    """One statement of the seed: ``ref`` (figure/table), ``text`` (paraphrase), and, where the
    statement is a number, its ``key``, ``value`` and ``unit``."""

    ref: str
    text: str
    key: str = ""
    value: float | None = None
    unit: str = ""


@dataclass(frozen=True)
class Study:
    """One of the seed's studies: an ``id`` (the report section's anchor), ``title``, the figures
    and tables it spans (``refs``), the seed's setting (``setting``) and its ``claims``."""

    id: str
    title: str
    refs: str
    setting: str
    claims: tuple[Claim, ...] = field(default_factory=tuple)

    def value(self, key: str) -> float:
        """The number the seed states under ``key`` (KeyError if it states none)."""
        for c in self.claims:
            if c.key == key and c.value is not None:
                return c.value
        raise KeyError(f"{self.id}: the seed states no number '{key}'")


BEARING = Study(
    "fig8-bearing", "Bearing stiffness and damping against speed", "Fig. 8",
    "cylindrical journal bearing of the seed's Table 1 (lost), several eccentricities",
    (Claim("Fig. 8", "At every eccentricity the oil-film stiffness along X and Y falls as the speed rises."),
     Claim("Fig. 8", "The damping first falls, then rises to a peak, and finally levels off."),
     Claim("Fig. 8", "At eccentricity 0.7 the curves are steepest: the bearing is most sensitive to speed.",
           "steepest_eccentricity", 0.7, "-")),
)

MATERIALS = Study(
    "fig10-materials", "Ring materials", "Fig. 10, Table 3",
    "input power 100 kW, input speed 8000 rpm, the seed's gear pair of Table 2 (lost)",
    (Claim("Fig. 10", "setting: input power", "power_kW", 100.0, "kW"),
     Claim("Fig. 10", "setting: input speed", "speed_rpm", 8000.0, "rpm"),
     Claim("Fig. 10(a)", "Without the elastic web the DLC of branch 1 is 0.059387.", "rigid_dlc_1", 0.059387, "-"),
     Claim("Fig. 10(a)", "Without the elastic web the DLC of branch 2 is 0.059439.", "rigid_dlc_2", 0.059439, "-"),
     Claim("Fig. 10(b)", "Beryllium copper: p2g2 carries the largest DLC, 1.158443.", "beryllium_copper_dlc_p2g2",
           1.158443, "-"),
     Claim("Fig. 10(b)", "Beryllium copper: the branches' DLCs differ by 21.68 %.", "beryllium_copper_imbalance",
           21.68, "%"),
     Claim("Fig. 10(c)", "Ni40Cr20Co20Mo: the branches' DLCs differ by 7.64 %.", "ni40cr20co20mo_imbalance",
           7.64, "%"),
     Claim("Fig. 10(d)", "Spring steel: the branches' DLCs differ by 21.55 %, p2g2 the larger.",
           "spring_steel_imbalance", 21.55, "%"),
     Claim("Fig. 10(e)", "Silicone rubber: both DLCs are very close to 1 and hardly differ (the best sharing).",
           "silicone_rubber_imbalance", 0.0, "%"),
     Claim("Fig. 10", "Ranking of load sharing: silicone rubber best, then Ni40Cr20Co20Mo, then spring steel "
           "and beryllium copper.")),
)

SPEED_POWER = Study(
    "fig11-14-speed-power", "Speed and power: RMS acceleration and bifurcation", "Fig. 11-14",
    "silicone-rubber and Ni40Cr20Co20Mo webs; speed and power ranges not stated beyond the values below",
    (Claim("Fig. 11", "The RMS relative acceleration has several resonance peaks against speed (the resonance "
           "and half of it), with several jumps at low speed."),
     Claim("Fig. 11", "Silicone damps better at low speed, the superalloy at high speed."),
     Claim("Fig. 12", "The system is chaotic at about 5000 rpm.", "chaotic_rpm", 5000.0, "rpm"),
     Claim("Fig. 12", "It bifurcates into a period-2 motion at about 7000 rpm, then turns chaotic again.",
           "period2_rpm", 7000.0, "rpm"),
     Claim("Fig. 12", "A periodic window near 10000 rpm, then period-1 motion up to the top speed.",
           "period1_from_rpm", 10000.0, "rpm"),
     Claim("Fig. 12", "Silicone shows the larger chaotic region; the superalloy the larger periodic region."),
     Claim("Fig. 13", "The RMS acceleration grows with the input power; jumps at low power, none at high power."),
     Claim("Fig. 14", "At low power the motion is chaotic (superalloy) or chaotic mixed with multi-period "
           "(silicone)."),
     Claim("Fig. 14", "Above 2000 kW both webs move with period 1.", "period1_above_kW", 2000.0, "kW")),
)

FLUCTUATION = Study(
    "fig15-16-fluctuation", "Input and output torque fluctuations", "Fig. 15-16",
    "fluctuation rates bd1 (input, Eq. 34) and bd2 (output, Eq. 35); their range is not stated",
    (Claim("Fig. 15(a)", "The DLC grows with the input fluctuation rate, with a small slope."),
     Claim("Fig. 15(b)", "The input fluctuation hardly changes the LSC."),
     Claim("Fig. 16(a)", "The output fluctuation raises the DLC more than the input fluctuation does."),
     Claim("Fig. 16(b)", "The output fluctuation hardly changes the LSC either."),
     Claim("Fig. 16", "The output (load) excitation matters more than the input excitation.")),
)

GROOVES = Study(
    "fig17-19-grooves", "Relief grooves", "Fig. 17-19",
    "the experimental pinion relief groove of 30 mm diameter, smaller and larger ones; gear groove up to 70 mm",
    (Claim("Fig. 17", "The experimental pinion groove diameter.", "pinion_groove_diameter_mm", 30.0, "mm"),
     Claim("Fig. 17", "Silicone web: DLC and LSC do not change with the pinion groove diameter."),
     Claim("Fig. 17", "Superalloy web: between 30 and 45 mm the power flow's larger share moves from the input-end "
           "half to the far half; the difference grows with the diameter.", "pinion_groove_upper_mm", 45.0, "mm"),
     Claim("Fig. 18", "Superalloy web: the dynamic load falls as the gear groove diameter grows; at 70 mm the "
           "halves' LSCs are almost equal (the groove reaches the root diameter).", "gear_groove_equal_mm", 70.0,
           "mm"),
     Claim("Fig. 18", "Silicone web: good load sharing at every gear groove diameter."),
     Claim("Fig. 19", "Superalloy web: the load sharing worsens as the groove length grows."),
     Claim("Fig. 19", "Silicone web: good sharing, but the dynamic load rises for a very short groove.")),
)

WEB_MASS = Study(
    "fig20-web-mass", "Web mass", "Fig. 20",
    "gear web mass scaled by 0.01, 0.1, 1 and 10",
    (Claim("Fig. 20", "Down to 0.1 times the web mass neither DLC nor LSC changes.", "unchanged_down_to", 0.1, "-"),
     Claim("Fig. 20", "At 0.01 times the web mass the DLC rises sharply and the sharing worsens.",
           "worse_at", 0.01, "-")),
)

STUDIES: tuple[Study, ...] = (BEARING, MATERIALS, SPEED_POWER, FLUCTUATION, GROOVES, WEB_MASS)
"""The seed's studies in the paper's order."""

TABLE3_IMBALANCE_PERCENT = {m: MATERIALS.value(f"{m}_imbalance") for m in
                            ("beryllium_copper", "ni40cr20co20mo", "spring_steel", "silicone_rubber")}
"""The seed's Table 3 / Fig. 10 imbalance |DLC_1 - DLC_2| / mean, %, per ring material."""
