"""Mesh stiffness of an involute spur pair from its geometry (potential-energy method).

Each tooth is a non-uniform cantilever on its base circle (eqs. 1-2 of the
paper): Hertzian contact, bending, shear and axial-compression energies of the
involute tooth, written with the angle integrals of the potential-energy
method (Yang & Lin; Tian; Wu, Zuo & Parey), plus the fillet-foundation
deflection of Sainsot, Velex & Duverger (2004). A tooth pair's stiffness is the
series combination of its ten contributions; the mesh stiffness is the sum over
the pairs in contact, over one mesh cycle (single- and double-tooth zones from
the contact ratio). Its Fourier series (eq. 3) gives k_m and the harmonics, and
:func:`mesh_groups` gives the dimensionless groups of eq. (26) for SpurGearMesh.

Simplification, as in those references: the tooth is integrated from the base
circle; the part between root and base circle enters through the foundation term.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import quad

from .model import MESH

__all__ = ["GearPair", "MeshStiffness", "contact_ratio", "mesh_groups", "mesh_stiffness"]

# Sainsot et al. (2004) polynomial coefficients A..F for L*, M*, P*, Q*.
_SAINSOT = {
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}


@dataclass(frozen=True)
class GearPair:
    """A standard involute spur pair (no profile shift). SI units.

    Attributes
    ----------
    module, z1, z2, alpha, face_width : gear data (m, -, -, rad, m)
    E, nu : Young's modulus (Pa) and Poisson's ratio of both gears
    ha, c : addendum and tip-clearance coefficients
    bore_ratio : root radius / bore radius of both gear bodies (Sainsot's h)
    """

    module: float = 0.005
    z1: int = 20
    z2: int = 40
    alpha: float = float(np.deg2rad(20.0))
    face_width: float = 0.02
    E: float = 206e9
    nu: float = 0.3
    ha: float = 1.0
    c: float = 0.25
    bore_ratio: float = 2.0

    def radii(self, z: int) -> dict[str, float]:
        """Pitch, base, tip and root radii of a gear with z teeth."""
        r = self.module * z / 2
        return {"r": r, "rb": r * np.cos(self.alpha), "ra": r + self.ha * self.module,
                "rf": r - (self.ha + self.c) * self.module}


def contact_ratio(g: GearPair) -> float:
    """Transverse contact ratio, closed form: (sqrt(ra1²-rb1²) + sqrt(ra2²-rb2²) - a sin α) / (π m cos α)."""
    p1, p2 = g.radii(g.z1), g.radii(g.z2)
    a = p1["r"] + p2["r"]
    return (np.sqrt(p1["ra"] ** 2 - p1["rb"] ** 2) + np.sqrt(p2["ra"] ** 2 - p2["rb"] ** 2)
            - a * np.sin(g.alpha)) / (np.pi * g.module * np.cos(g.alpha))


def _inv(a: float) -> float:
    return float(np.tan(a) - a)


def _tooth_compliance(g: GearPair, z: int, alpha1: float) -> float:
    """Bending + shear + axial + foundation compliance of one tooth for load angle alpha1 (m/N)."""
    E, nu, L = g.E, g.nu, g.face_width
    a2 = np.pi / (2 * z) + _inv(g.alpha)  # half tooth angle on the base circle
    ca1, sa1 = np.cos(alpha1), np.sin(alpha1)

    def den(a: float) -> float:
        return np.sin(a) + (a2 - a) * np.cos(a)

    def bend(a: float) -> float:
        lever = 1 + ca1 * ((a2 - a) * np.sin(a) - np.cos(a))
        return 3 * lever**2 * (a2 - a) * np.cos(a) / (2 * E * L * den(a) ** 3)

    def shear(a: float) -> float:
        return 1.2 * (1 + nu) * (a2 - a) * np.cos(a) * ca1**2 / (E * L * den(a))

    def axial(a: float) -> float:
        return (a2 - a) * np.cos(a) * sa1**2 / (2 * E * L * den(a))

    kb = quad(bend, -alpha1, a2, limit=200)[0]
    ks = quad(shear, -alpha1, a2, limit=200)[0]
    ka = quad(axial, -alpha1, a2, limit=200)[0]
    # fillet foundation (Sainsot et al. 2004)
    rad = g.radii(z)
    rho = g.c / (1 - np.sin(g.alpha))  # cutter tip radius / module
    theta_f = (np.pi / 2 + 2 * np.tan(g.alpha) * (g.ha - rho) + 2 * rho / np.cos(g.alpha)) / z
    h = g.bore_ratio
    coef = {k: A / theta_f**2 + B * h**2 + C * h / theta_f + D / theta_f + Ee * h + F
            for k, (A, B, C, D, Ee, F) in _SAINSOT.items()}
    u_f = rad["rb"] / ca1 - rad["rf"]
    s_f = 2 * rad["rf"] * theta_f
    kf = ca1**2 / (E * L) * (coef["L"] * (u_f / s_f) ** 2 + coef["M"] * u_f / s_f
                             + coef["P"] * (1 + coef["Q"] * np.tan(alpha1) ** 2))
    return kb + ks + ka + kf


def pair_stiffness(g: GearPair, s: float) -> float:
    """Return the stiffness (N/m) of one tooth pair in contact at distance s from the pitch point.

    s is measured along the line of action, positive towards the pinion tip.
    """
    p1, p2 = g.radii(g.z1), g.radii(g.z2)
    roll1 = np.tan(g.alpha) + s / p1["rb"]  # roll angles of the contact point on each involute
    roll2 = np.tan(g.alpha) - s / p2["rb"]
    a1 = roll1 - (np.pi / (2 * g.z1) + _inv(g.alpha))
    a2 = roll2 - (np.pi / (2 * g.z2) + _inv(g.alpha))
    hertz = 4 * (1 - g.nu**2) / (np.pi * g.E * g.face_width)
    return 1.0 / (hertz + _tooth_compliance(g, g.z1, a1) + _tooth_compliance(g, g.z2, a2))


@dataclass
class MeshStiffness:
    """Mesh stiffness over one mesh cycle and its Fourier series (eq. 3).

    Attributes
    ----------
    theta : ndarray
        Mesh phase z1·φ1 over one cycle [0, 2π) (rad).
    k : ndarray
        Mesh stiffness at theta (N/m).
    k_m : float
        Mean mesh stiffness.
    amplitudes, phases : ndarray
        Harmonics i = 1..n: k(θ) ≈ k_m [1 + Σ amplitudes[i-1] cos(iθ + phases[i-1])].
    contact_ratio : float
    pair : GearPair
    """

    theta: np.ndarray
    k: np.ndarray
    k_m: float
    amplitudes: np.ndarray
    phases: np.ndarray
    contact_ratio: float
    pair: GearPair = field(default_factory=GearPair)

    def series(self, theta: np.ndarray, n: int | None = None) -> np.ndarray:
        """Return the truncated Fourier series with n harmonics at theta."""
        n = len(self.amplitudes) if n is None else n
        out = np.ones_like(np.asarray(theta, dtype=float))
        for i in range(n):
            out = out + self.amplitudes[i] * np.cos((i + 1) * np.asarray(theta) + self.phases[i])
        return self.k_m * out

    @property
    def per_face_width(self) -> float:
        """k_m / face width in N/(mm·µm), the unit of ISO 6336-1's c_γα."""
        return self.k_m / self.pair.face_width * 1e-9


def mesh_stiffness(pair: GearPair | None = None, samples: int = 360, harmonics: int = 5) -> MeshStiffness:
    """Mesh stiffness of ``pair`` over one mesh cycle.

    Parameters
    ----------
    pair : GearPair, optional
        Default: the paper's gear (m = 5 mm, z = 20/40, α = 20°), face width 20 mm, steel.
    samples : int
        Points per mesh cycle.
    harmonics : int
        Fourier harmonics kept.
    """
    g = pair or GearPair()
    p1, p2 = g.radii(g.z1), g.radii(g.z2)
    g_f = np.sqrt(p1["ra"] ** 2 - p1["rb"] ** 2) - p1["r"] * np.sin(g.alpha)  # recess (pinion tip side)
    g_a = np.sqrt(p2["ra"] ** 2 - p2["rb"] ** 2) - p2["r"] * np.sin(g.alpha)  # approach (wheel tip side)
    p_b = np.pi * g.module * np.cos(g.alpha)
    theta = 2 * np.pi * np.arange(samples) / samples
    k = np.zeros(samples)
    for n, th in enumerate(theta):
        s0 = -g_a + th / (2 * np.pi) * p_b  # the pair that entered mesh at theta = 0
        for j in range(-1, int(np.ceil((g_a + g_f) / p_b)) + 1):
            s = s0 + j * p_b
            if -g_a <= s <= g_f:
                k[n] += pair_stiffness(g, s)
    c = np.fft.rfft(k) / samples
    amps = 2 * np.abs(c[1:harmonics + 1]) / c[0].real
    phases = np.angle(c[1:harmonics + 1])
    return MeshStiffness(theta, k, float(c[0].real), amps, phases, float(contact_ratio(g)), g)


def mesh_groups(ms: MeshStiffness, I1: float, I2: float, w1: float, b_c: float, tau_2: float = 0.0,  # noqa: N803 - the paper's names
                e_a: float = 0.0, xi: float = 0.05) -> dict[str, float]:
    """Dimensionless groups of eq. (26) for SpurGearMesh at constant pinion speed ``w1``.

    Parameters
    ----------
    ms : MeshStiffness
        The mesh stiffness (k_m and harmonics).
    I1, I2 : float
        Moments of inertia (kg m²).
    w1 : float
        Pinion speed (rad/s); the mesh frequency is z1·w1.
    b_c : float
        Length scale (m).
    tau_2 : float
        Load torque on the wheel (N m).
    e_a : float
        Static transmission-error amplitude (m).
    xi : float
        Damping ratio.

    Returns
    -------
    dict
        ``s``, ``s2``, ``s3``, ``omega_h``, ``F_m``, ``F_h``, ``xi``, ``b`` per unit backlash scale, plus
        ``omega_0`` (rad/s) and ``m_e`` (kg) — SpurGearMesh parameters, with dimensionless time ω0·t.
    """
    g = ms.pair
    rb1, rb2 = g.radii(g.z1)["rb"], g.radii(g.z2)["rb"]
    m_e = I1 * I2 / (I1 * rb2**2 + I2 * rb1**2)
    w0 = float(np.sqrt(ms.k_m / m_e))
    return {MESH.s: float(ms.amplitudes[0]), MESH.s2: float(ms.amplitudes[1]), MESH.s3: float(ms.amplitudes[2]),
            MESH.omega_h: g.z1 * w1 / w0, MESH.F_m: tau_2 / (rb2 * ms.k_m * b_c), MESH.F_h: e_a / b_c, MESH.xi: xi,
            "omega_0": w0, "m_e": m_e}
