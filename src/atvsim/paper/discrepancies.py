"""Where the printed seed paper is ambiguous or inconsistent, and what atvsim does.

Each entry is (topic, what the paper prints, what atvsim does and why). The
list is written into ``REPORT.md`` by ``atvsim reproduce`` and into the docs.
"""

from __future__ import annotations

#: Every discrepancy as (topic, what the paper prints, what atvsim does and why).
DISCREPANCIES: list[tuple[str, str, str]] = [
    (
        "Table I: L2H",
        "Table I prints 'L1H/m 0.5' twice and no L2H.",
        "Read literally (preset paper-table1, L2H = 0.5 m) R1/R2 = 1 for every alpha, which "
        "contradicts Fig. 5(c) (rising to about 1.03 at 0.8 rad) and the text (L1H < L2H gives "
        "R1/R2 > 1). L2H = 0.6 m (preset paper-fig5, the default for reproduction) gives "
        "R1/R2 = 1.033 at 0.8 rad and R1 = 11.0 m at 0.1 rad, matching Figs. 5(a) and 5(c).",
    ),
    (
        "Table I: resistance coefficients",
        "epsilon (longitudinal, eq. (15)) = 0.6 and the steer-resistance coefficient = 0.06.",
        "Kept as printed for the paper's presets, but physically the motion resistance is "
        "about 0.06 and the lateral (steer) resistance about 0.6; the appendix confirms which "
        "symbol is which (t1 carries m1 g epsilon_r, t3 carries (L1/4 + D1^2/L1) m1 g epsilon_s).",
    ),
    (
        "Table I: 'hy2c'",
        "The rear CG height is printed as 'hy2c'.",
        "Read as h2c = 0.25 m.",
    ),
    (
        "Table I: missing data",
        "No yaw inertias, no number of road wheels, no speed for Fig. 7.",
        "Yaw inertia I = m (L^2 + B^2)/12 (uniform box over contact length x gauge); 5 road "
        "wheels per side; Fig. 7 at the 1 m/s of Fig. 6. All are stated assumptions.",
    ),
    (
        "Sign convention of eqs. (2), (3), (9), (13)",
        "The text puts y to the left, but the printed signs belong to a y-to-the-right "
        "(or clockwise-yaw) frame, e.g. v2x = v1x cos(a) + (v1y + w1 L1H) sin(a).",
        "ISO 8855 throughout (x forward, y left, yaw counter-clockwise): "
        "v2x = v1x cos(a) - (v1y - w1 L1H) sin(a), "
        "v2y = v1x sin(a) + (v1y - w1 L1H) cos(a) - w2 L2H, a_x = dvx/dt - w vy, "
        "a_y = dvy/dt + w vx, D = -vy/w. The tests check the physics (a left turn has w1 > 0, "
        "the outer right track is faster) and eq. (5) against numerical differentiation of (2).",
    ),
    (
        "Eq. (10): A_ij",
        "A_ij = v_ij / w_i with v_ij undefined.",
        "v_ij is read as the longitudinal sliding velocity of track ij, eq. (12): "
        "A_ij = (v_ix - w_i y_j - u_ij) / w_i, zero for a track rolling without slip.",
    ),
    (
        "Road-wheel spacing",
        "Eq. (13) and (16) space road wheels by L/(n-1); eq. (20) by L/n.",
        "L/(n-1): the first and last road wheels at +-L/2.",
    ),
    (
        "Pitch load transfer sign",
        "The pitch terms of (16) (+3(n-2k+1)...) and (21) (-6x/L^3...) have opposite signs if "
        "k = 1 is the front wheel; the paper never says which end k = 1 is.",
        "The sign is derived from the moment balance (a backward pull at hH loads the rear of "
        "the front unit).",
    ),
    (
        "Fig. 5 captions",
        "Fig. 5(b) is captioned 'Relation between R1 and alpha' and 5(c) 'Relation between R1 "
        "and R2'.",
        "They show R2 vs alpha and R1/R2 vs alpha; atvsim labels them so.",
    ),
    (
        "Fig. 6 range",
        "The text says the maximal steering angle is 45 deg; the axes are ticked to 0.6 rad.",
        "Fig. 6 is drawn over 0..pi/4 rad.",
    ),
    (
        "Centrifugal force counted twice (eqs. (26)-(32))",
        "An explicit centrifugal force m v^2/R is added on top of m a, whose a already holds "
        "the centripetal acceleration; moments about the instantaneous steering centre.",
        "The consistent Newton-Euler formulation (moments about each CG, centripetal term "
        "once) is the default; the printed form is formulation='paper' (--formulation paper), "
        "with F_ic = m (dphi/dt) (v_y, -v_x) from (11) (affine in the accelerations) and the ICR "
        "offset kept inside the contact. The difference grows as v^2/R (figure 'formulations').",
    ),
    (
        "Appendix matrix (34)",
        "Row 4 of the matrix prints 'a41 a32 a43 a44'.",
        "a32 read as a42 (a typo); a42 is defined in the appendix.",
    ),
    (
        "Appendix a32 (row 3)",
        "a32 = m1 (sigma4 sin a - cos a) + m2 cos a.",
        "Assembled from (30) with (33) it is m1 (cos a - sigma4 sin a) + m2 cos a: the m1 bracket has "
        "the wrong sign; the appendix's own T3 (t2 term (cos a - sigma4 sin a) t2) has the right one "
        "(atvsim paper audit).",
    ),
    (
        "Appendix t6",
        "t6 contains (F21d - F22d) B/2.",
        "That rear thrust moment is already in (35) as b43 = B/2, b44 = -B/2; taken literally it is "
        "counted twice. The audit's T4 leaves it out of t6 and then agrees.",
    ),
    (
        "Eq. (24) vs (21)",
        "(24): the roll term of F1jr has the plus sign for the inside track j = 1.",
        "(21) gives the inside track the minus sign; the appendix follows (21) (t3 has + h1c eps_r F1cy), "
        "and so does atvsim.",
    ),
]


def as_markdown() -> str:
    """The list as a Markdown table."""
    rows = ["| topic | the paper prints | atvsim |", "|---|---|---|"]
    for topic, printed, ours in DISCREPANCIES:
        rows.append(f"| {topic} | {printed} | {ours} |")
    return "\n".join(rows) + "\n"
