"""Shear at the belt (track surface types) and Bekker's bulldozing resistance of one track.

Units-free, scalar code that numba compiles inline (see `atvsim.core._jit`); SI inside
(Pa, N, m; angles as their tangents). `atvsim.core.terra` integrates the shear law
``tau = (c + p tan(phi)) (1 - exp(-j / K))`` over the contact; this module gives the
strength parameters (c, tan(phi)) that law uses for each track surface, and the bulldozing
resistance of the soil pushed ahead of a track that sinks.

Track surfaces (``surface``):

- `SURFACE_SOIL`: the shear plane in the soil (the soil's own c and phi), today's law: the
  grousers are close and deep enough that the soil between them shears as a block, with no
  side shear (the classical Janosi-Hanamoto track).
- `SURFACE_RUBBER`: a smooth rubber belt shears against the soil with the belt-soil adhesion
  c_a and friction angle delta; the weaker of the two strengths governs,
  ``tau_max = min(c + p tan(phi), c_a + p tan(delta))`` (Wong, Theory of Ground Vehicles,
  4th ed., 2008, ch. 2: the shear strength of a rubber-terrain interface). The minimum is
  taken at the track's static mean pressure ``p0 = W0 / (b L)`` so that the force stays
  affine in the load moments; it is exact whenever ``c_a <= c`` and ``delta <= phi`` (the belt
  governs at every pressure), and otherwise exact for the loads on the same side of the
  crossover pressure ``(c - c_a) / (tan(delta) - tan(phi))`` as the static one.
- `SURFACE_GROUSERS`: steel grousers of height h shear the soil at their tips and on the
  two sides of the sheared soil block (Bekker, Theory of Land Locomotion, 1956; Off-the-Road
  Locomotion, 1960; quoted by Wong, ch. 2, thrust of a track with grousers):

      F_max = A c (1 + 2 h / b) + W tan(phi) (1 + 0.64 (h / b) arccot(h / b))

  i.e. the soil law with ``c (1 + 2h/b)`` and ``tan(phi) (1 + 0.64 (h/b) arccot(h/b))``; the
  Janosi-Hanamoto factor of the slip multiplies both, as in the sources.

Bulldozing (Bekker, Introduction to Terrain-Vehicle Systems, University of Michigan Press,
1969): a track of width b sunk by z pushes a wedge of soil ahead of it against the soil's
passive resistance,

    R_b = b (0.67 c z K_pc + 0.5 gamma_s z^2 K_pgamma)
    K_pc = (N_c - tan(phi)) cos^2(phi),   K_pgamma = (2 N_gamma / tan(phi) + 1) cos^2(phi)

with Terzaghi's bearing-capacity factors (`terzaghi_factors`) and the soil's unit weight
gamma_s. This is the form used for tracks and plates; Wong's book gives, for wheels, the
longer form with the angle of approach, which this one does not replace.
"""

from __future__ import annotations

import math

from ._jit import inline

#: Track surface: the shear plane in the soil (the soil's own c, phi; no side shear).
SURFACE_SOIL = 0
#: Track surface: a rubber belt, belt-soil adhesion and friction angle; the weaker strength governs.
SURFACE_RUBBER = 1
#: Track surface: steel grousers of a height h, tip shear plus the side shear of the sheared block (Bekker).
SURFACE_GROUSERS = 2

#: Terzaghi's N_c at phi = 0 (the limit of (N_q - 1) / tan(phi)): 3 pi / 2 + 1.
_NC_PHI0 = 1.5 * math.pi + 1.0


@inline
def grouser_factors(h, b):
    """Bekker's grouser factors on cohesion and friction: ``(1 + 2h/b, 1 + 0.64 (h/b) arccot(h/b))``.

    ``h`` the grouser height, ``b`` the track width (m); ``h = 0`` gives (1, 1).
    """
    if h <= 0.0:
        return 1.0, 1.0
    r = h / b
    return 1.0 + 2.0 * r, 1.0 + 0.64 * r * math.atan(1.0 / r)


@inline
def shear_strength(surface, c, tanphi, ca, tandelta, h, b, p0):
    """Strength parameters ``(c_eff, tan_eff)`` (Pa, -) of the shear law for a track surface.

    Parameters
    ----------
    surface : int
        `SURFACE_SOIL`, `SURFACE_RUBBER` or `SURFACE_GROUSERS`.
    c, tanphi : float
        Soil cohesion (Pa) and tan of its angle of shearing resistance.
    ca, tandelta : float
        Belt-soil adhesion (Pa) and tan of the belt-soil friction angle (rubber belt).
    h : float
        Grouser height, m (grousers).
    b : float
        Track width, m.
    p0 : float
        Static mean pressure of the track, Pa: where the rubber belt's minimum is taken.
    """
    if surface == SURFACE_RUBBER:
        if ca + p0 * tandelta < c + p0 * tanphi:
            return ca, tandelta
        return c, tanphi
    if surface == SURFACE_GROUSERS:
        fc, ff = grouser_factors(h, b)
        return c * fc, tanphi * ff
    return c, tanphi


@inline
def terzaghi_factors(tanphi):
    """Terzaghi's bearing-capacity factors ``(N_c, N_q, N_gamma)`` for the shearing angle atan(tanphi).

    ``N_q = exp(2 (3 pi / 4 - phi / 2) tan(phi)) / (2 cos^2(pi / 4 + phi / 2))`` and
    ``N_c = (N_q - 1) / tan(phi)`` (Terzaghi, Theoretical Soil Mechanics, 1943; N_c -> 3 pi / 2 + 1
    at phi = 0); Terzaghi gave N_gamma only as a chart: ``N_gamma = 2 (N_q + 1) tan(phi) /
    (1 + 0.4 sin(4 phi))``, Coduto's fit to it (Foundation Design, 2nd ed., 2001).
    """
    phi = math.atan(tanphi)
    cp = math.cos(0.25 * math.pi + 0.5 * phi)
    nq = math.exp((1.5 * math.pi - phi) * tanphi) / (2.0 * cp * cp)
    nc = (nq - 1.0) / tanphi if tanphi > 1e-8 else _NC_PHI0
    ng = 2.0 * (nq + 1.0) * tanphi / (1.0 + 0.4 * math.sin(4.0 * phi))
    return nc, nq, ng


@inline
def bulldozing_coefficients(tanphi):
    """Bekker's ``(K_pc, K_pgamma)``: ``(N_c - tan(phi)) cos^2(phi)``, ``(2 N_gamma / tan(phi) + 1) cos^2(phi)``.

    ``2 N_gamma / tan(phi)`` is evaluated as ``4 (N_q + 1) / (1 + 0.4 sin(4 phi))`` (the fit of
    `terzaghi_factors` divided through), finite at phi = 0.
    """
    phi = math.atan(tanphi)
    nc, nq, _ = terzaghi_factors(tanphi)
    c2 = math.cos(phi) ** 2
    return (nc - tanphi) * c2, (4.0 * (nq + 1.0) / (1.0 + 0.4 * math.sin(4.0 * phi)) + 1.0) * c2


@inline
def bulldozing_resistance(b, z, c, tanphi, gamma):
    """Bekker's bulldozing resistance (N) of a track of width ``b`` (m) sunk by ``z`` (m).

    ``R_b = b (0.67 c z K_pc + 0.5 gamma z^2 K_pgamma)`` with ``c`` the cohesion (Pa) and
    ``gamma`` the soil's unit weight (N/m^3); 0 for ``z <= 0``.
    """
    if z <= 0.0:
        return 0.0
    kpc, kpg = bulldozing_coefficients(tanphi)
    return b * (0.67 * c * z * kpc + 0.5 * gamma * z * z * kpg)


@inline
def bulldozing_linearised(W0, L, b, kc, kphi, n, c, tanphi, gamma, zm=0.0):
    """``R_b`` (N) at the Bekker sinkage of the static load ``W0`` (N) and ``dR_b/dW`` there (-).

    ``z0 = (W0 / (b L k))^(1/n)``, ``k = k_c / b + k_phi``; ``dz/dW = z0 / (n W0)``, so
    ``dR_b/dW = b (0.67 c K_pc + gamma z0 K_pgamma) z0 / (n W0)``. Returns (0, 0) for ``W0 <= 0``.

    In a rut of depth ``zm`` (m; the sinkage the soil ahead already has) the track pushes only the
    layer below it: ``R_b`` at the depth ``z0 - zm``, ``dR_b/dW = b (0.67 c K_pc + gamma (z0 - zm)
    K_pgamma) z0 / (n W0)``; (0, 0) where ``z0 <= zm`` (the rut is as deep: nothing ahead to push).
    """
    if W0 <= 0.0:
        return 0.0, 0.0
    z0 = (W0 / (b * L * (kc / b + kphi))) ** (1.0 / n)
    dz = z0 - zm
    if dz <= 0.0:
        return 0.0, 0.0
    kpc, kpg = bulldozing_coefficients(tanphi)
    rb = b * (0.67 * c * dz * kpc + 0.5 * gamma * dz * dz * kpg)
    return rb, b * (0.67 * c * kpc + gamma * dz * kpg) * z0 / (n * W0)
