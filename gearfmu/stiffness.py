"""Mesh stiffness of an involute spur pair from its geometry (potential-energy method).

Each tooth is a non-uniform cantilever on its base circle (eqs. 1-2 of the
paper): Hertzian contact, bending, shear and axial-compression energies of the
involute tooth, written with the angle integrals of the potential-energy
method (Yang & Lin; Tian; Wu, Zuo & Parey), plus the fillet-foundation
deflection of Sainsot, Velex & Duverger (2004). A tooth pair's stiffness is the
series combination of its ten contributions; the mesh stiffness is the sum over
the pairs in contact, over one mesh cycle (single- and double-tooth zones from
the contact ratio). Its Fourier series (eq. 3) gives k_m and the harmonics, and
:func:`gear_parameters` turns a gear at an operating point into SpurGearMesh parameters (eq. 26) and
the scales back to SI.

Simplification, as in those references: the tooth is integrated from the base
circle; the part between root and base circle enters through the foundation term.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np
from scipy.integrate import quad

from .analysis.probability.uncertainty import Distribution
from .fmi.model import MESH, PAIR

__all__ = ["GearPair", "GearParameters", "MeshStiffness", "Scales", "check_pair", "contact_ratio", "gear_parameters",
           "mesh_stiffness", "single_pitch_tolerance", "undercut_limit"]

# Sainsot et al. (2004) polynomial coefficients A..F for L*, M*, P*, Q*.
_SAINSOT = {
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}


@dataclass(frozen=True)
class GearPair:
    """An involute spur pair, with profile shift, at its working (zero-backlash) centre distance. SI units.

    Values are checked: a module, face width or pressure angle typed in the wrong unit (``module=4``,
    ``alpha=20``), a tooth count below the undercut limit for its profile shift, a non-finite or negative value
    raise ValueError naming the field.

    Attributes
    ----------
    module, z1, z2, alpha, face_width : gear data (m, -, -, rad, m)
    E, nu : Young's modulus (Pa) and Poisson's ratio of both gears
    ha, c : addendum and tip-clearance coefficients
    bore_ratio : root radius / bore radius of both gear bodies (Sainsot's h)
    x1, x2 : profile shift coefficients of pinion and wheel. The tip and root radii move by x·m (no tip
        shortening), the working pressure angle follows from inv α_w = inv α + 2 tan α (x1 + x2)/(z1 + z2),
        the centre distance is a_w = a cos α / cos α_w, and the contact ratio and the mesh stiffness's path
        of contact and tooth thickness take them; the fillet-foundation term (Sainsot et al.) keeps the
        unshifted root geometry (its fit has no shift).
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
    x1: float = 0.0
    x2: float = 0.0

    def __post_init__(self) -> None:
        check_pair(self)

    def shift(self, z: int) -> float:
        """Return the profile shift coefficient of the gear with z teeth (x1 for the pinion).

        Parameters
        ----------
        z : int
            Number of teeth (z1 or z2).

        Returns
        -------
        float
            Its profile shift coefficient (x1 where z1 = z2).
        """
        return self.x1 if z == self.z1 else self.x2 if z == self.z2 else 0.0

    def radii(self, z: int, x: float | None = None) -> dict[str, float]:
        """Return the pitch, base, tip and root radii of a gear with z teeth.

        Parameters
        ----------
        z : int
            Number of teeth.
        x : float, optional
            Profile shift coefficient (default: :meth:`shift` of z).

        Returns
        -------
        dict
            ``"r"`` (reference), ``"rb"`` (base), ``"ra"`` (tip) and ``"rf"`` (root) radii (m).
        """
        x = self.shift(z) if x is None else x
        r = self.module * z / 2
        return {"r": r, "rb": r * np.cos(self.alpha), "ra": r + (self.ha + x) * self.module,
                "rf": r - (self.ha + self.c - x) * self.module}

    @property
    def working_pressure_angle(self) -> float:
        """The working pressure angle α_w (rad): inv α_w = inv α + 2 tan α (x1 + x2) / (z1 + z2)."""
        if self.x1 + self.x2 == 0.0:
            return self.alpha
        target = _inv(self.alpha) + 2 * np.tan(self.alpha) * (self.x1 + self.x2) / (self.z1 + self.z2)
        return _inverse_involute(target)

    @property
    def centre_distance(self) -> float:
        """The working centre distance a_w = a cos α / cos α_w at zero backlash (m)."""
        a = self.module * self.z1 / 2 + self.module * self.z2 / 2  # r1 + r2, as the contact ratio had it
        aw = self.working_pressure_angle
        return a if aw == self.alpha else float(a * np.cos(self.alpha) / np.cos(aw))


def _inverse_involute(target: float) -> float:
    """Return the angle a in (0, π/2) with tan a - a = target (Newton from Cheng's start)."""
    a = float(np.cbrt(3 * target)) if target < 0.2 else 1.0
    for _ in range(60):
        f = np.tan(a) - a - target
        a_new = a - f / np.tan(a) ** 2
        if abs(a_new - a) < 1e-15:
            return float(a_new)
        a = a_new
    return float(a)


def undercut_limit(alpha: float, x: float = 0.0, ha: float = 1.0) -> float:
    """Return the fewest teeth without undercut for a rack-cut gear, 2 (ha − x) / sin² α.

    Parameters
    ----------
    alpha : float
        Pressure angle (rad).
    x : float
        Profile shift coefficient.
    ha : float
        Addendum coefficient of the rack.

    Returns
    -------
    float
        The limit (a tooth count z >= it is free of undercut).
    """
    return 2 * (ha - x) / np.sin(alpha) ** 2


def check_pair(g: GearPair) -> None:
    """Refuse a gear pair whose values are not finite, have the wrong sign, or look typed in the wrong unit.

    Parameters
    ----------
    g : GearPair
        The pair.

    Raises
    ------
    ValueError
        Naming the field, its value and, where a unit slip is likely, the unit meant.
    """
    _check_numbers(g)
    _check_units(g)
    for name, z, x in ((MESH.z1, g.z1, g.x1), (MESH.z2, g.z2, g.x2)):
        limit = undercut_limit(g.alpha, x, g.ha)
        if z < limit:
            raise ValueError(f"{name} = {z} is below the undercut limit {limit:.1f} teeth for its profile shift "
                             f"x = {x:g} at alpha = {np.rad2deg(g.alpha):g} deg: give more teeth or a profile shift "
                             f">= {g.ha - z * np.sin(g.alpha) ** 2 / 2:.3f}")


def _check_numbers(g: GearPair) -> None:
    """Every field a finite number, the tooth counts whole and >= 1."""
    teeth = (MESH.z1, MESH.z2)
    for f in fields(g):
        v = getattr(g, f.name)
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not np.isfinite(v):
            raise ValueError(f"{f.name} = {v!r} is invalid: it must be a finite number")
        if f.name in teeth and (not float(v).is_integer() or v < 1):
            raise ValueError(f"{f.name} = {v!r} is invalid: a number of teeth is a whole number >= 1")


def _check_units(g: GearPair) -> None:
    """Lengths and the pressure angle in SI, not in mm and degrees; the material constants in range."""
    for name, largest in ((MESH.module, 0.1), ("face_width", 2.0)):  # what a gear has, in m
        v = getattr(g, name)
        if not v > 0:
            raise ValueError(f"{name} = {v!r} m is invalid: it must be > 0")
        if v >= largest:
            raise ValueError(f"{name} = {v:g} m: did you mean '{v:g} mm'? (lengths are in m)")
    if not 0 < g.alpha < 1.0:
        hint = f": did you mean '{g.alpha:g} deg'? (angles are in rad)" if g.alpha >= 1.0 else ": it must be > 0"
        raise ValueError(f"{MESH.alpha} = {g.alpha!r} rad is invalid{hint}")
    if not (g.E > 0 and 0 <= g.nu < 0.5 and g.ha > 0 and g.c >= 0 and g.bore_ratio > 0):
        raise ValueError(f"E = {g.E!r}, nu = {g.nu!r}, ha = {g.ha!r}, c = {g.c!r}, bore_ratio = {g.bore_ratio!r}: "
                         "need E > 0, 0 <= nu < 0.5, ha > 0, c >= 0, bore_ratio > 0")


def contact_ratio(g: GearPair) -> float:
    """Return the transverse contact ratio in closed form.

    (sqrt(ra1² − rb1²) + sqrt(ra2² − rb2²) − a sin α) / (π m cos α).

    Parameters
    ----------
    g : GearPair
        The gear pair.

    Returns
    -------
    float
        The contact ratio ε.
    """
    p1, p2 = g.radii(g.z1, g.x1), g.radii(g.z2, g.x2)
    return (np.sqrt(p1["ra"] ** 2 - p1["rb"] ** 2) + np.sqrt(p2["ra"] ** 2 - p2["rb"] ** 2)
            - g.centre_distance * np.sin(g.working_pressure_angle)) / (np.pi * g.module * np.cos(g.alpha))


def _inv(a: float) -> float:
    return float(np.tan(a) - a)


def _half_tooth_angle(g: GearPair, z: int, x: float) -> float:
    """Half the tooth's angle on the base circle: π/(2z) + inv α, plus 2 x tan α / z for a profile shift."""
    a2 = np.pi / (2 * z) + _inv(g.alpha)
    return a2 + 2 * x * np.tan(g.alpha) / z if x else a2


def _tooth_compliance(g: GearPair, z: int, alpha1: float, x: float = 0.0) -> float:
    """Bending + shear + axial + foundation compliance of one tooth for load angle alpha1 (m/N)."""
    E, nu, L = g.E, g.nu, g.face_width
    a2 = _half_tooth_angle(g, z, x)  # half tooth angle on the base circle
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
    rad = g.radii(z, x)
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
    p1, p2 = g.radii(g.z1, g.x1), g.radii(g.z2, g.x2)
    aw = g.working_pressure_angle
    roll1 = np.tan(aw) + s / p1["rb"]  # roll angles of the contact point on each involute
    roll2 = np.tan(aw) - s / p2["rb"]
    a1 = roll1 - _half_tooth_angle(g, g.z1, g.x1)
    a2 = roll2 - _half_tooth_angle(g, g.z2, g.x2)
    hertz = 4 * (1 - g.nu**2) / (np.pi * g.E * g.face_width)
    return 1.0 / (hertz + _tooth_compliance(g, g.z1, a1, g.x1) + _tooth_compliance(g, g.z2, a2, g.x2))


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
        """Return the truncated Fourier series with n harmonics at theta.

        Parameters
        ----------
        theta : ndarray
            Mesh phases (rad).
        n : int, optional
            Harmonics (default: all kept).

        Returns
        -------
        ndarray
            The stiffness at ``theta`` (N/m).
        """
        n = len(self.amplitudes) if n is None else n
        out = np.ones_like(np.asarray(theta, dtype=float))
        for i in range(n):
            out = out + self.amplitudes[i] * np.cos((i + 1) * np.asarray(theta) + self.phases[i])
        return self.k_m * out

    @property
    def per_face_width(self) -> float:
        """Return k_m per face width in N/(mm·µm), the unit of ISO 6336-1's c_γα."""
        return self.k_m / self.pair.face_width * 1e-9


def mesh_stiffness(pair: GearPair | None = None, samples: int = 360, harmonics: int = 5) -> MeshStiffness:
    """Return the mesh stiffness of ``pair`` over one mesh cycle.

    Parameters
    ----------
    pair : GearPair, optional
        Default: the paper's gear (m = 5 mm, z = 20/40, α = 20°), face width 20 mm, steel.
    samples : int
        Points per mesh cycle.
    harmonics : int
        Fourier harmonics kept.

    Returns
    -------
    MeshStiffness
        The stiffness along the cycle, its mean, harmonics and the contact ratio.
    """
    g = pair or GearPair()
    p1, p2 = g.radii(g.z1, g.x1), g.radii(g.z2, g.x2)
    aw = g.working_pressure_angle
    rw1, rw2 = (p1["r"], p2["r"]) if aw == g.alpha else (p1["rb"] / np.cos(aw), p2["rb"] / np.cos(aw))
    g_f = np.sqrt(p1["ra"] ** 2 - p1["rb"] ** 2) - rw1 * np.sin(aw)  # recess (pinion tip side)
    g_a = np.sqrt(p2["ra"] ** 2 - p2["rb"] ** 2) - rw2 * np.sin(aw)  # approach (wheel tip side)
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


@dataclass(frozen=True)
class Scales:
    """What turns SpurGearMesh's dimensionless quantities back into SI (eq. 26).

    Attributes
    ----------
    omega_0 : float
        Natural frequency sqrt(k_m / m_e) (rad/s): time t = t̄ / omega_0.
    m_e : float
        Equivalent mass on the line of action (kg).
    b_c : float
        Length scale (m): transmission error x = x̄ · b_c, velocity = v̄ · b_c · omega_0.
    k_m : float
        Mean mesh stiffness (N/m): mesh force = k_m · b_c · (dimensionless force).
    """

    omega_0: float
    m_e: float
    b_c: float
    k_m: float

    def time(self, t: float | np.ndarray) -> float | np.ndarray:
        """Return the seconds of dimensionless time ``t``.

        Parameters
        ----------
        t : float or ndarray
            Dimensionless time.

        Returns
        -------
        float or ndarray
            Time in s.
        """
        return t / self.omega_0

    def length(self, x: float | np.ndarray) -> float | np.ndarray:
        """Return the metres of a dimensionless length (x, b').

        Parameters
        ----------
        x : float or ndarray
            Dimensionless length.

        Returns
        -------
        float or ndarray
            Length in m.
        """
        return x * self.b_c

    def force(self, f: float | np.ndarray) -> float | np.ndarray:
        """Return the newtons of a dimensionless force (mesh_force).

        Parameters
        ----------
        f : float or ndarray
            Dimensionless force.

        Returns
        -------
        float or ndarray
            Force in N.
        """
        return f * self.k_m * self.b_c


@dataclass(frozen=True)
class GearParameters:
    """A real gear at an operating point, as SpurGearMesh parameters (and as the equivalent SpurGearPair).

    Attributes
    ----------
    params : dict
        SpurGearMesh parameters, accepted by the FMU as they are (``gearfmu.classify(gp.params)``).
    scales : Scales
        omega_0, m_e, b_c, k_m: the way back to SI.
    pair : dict
        The same model as SpurGearPair parameters and constant inputs, starting in the same state: its
        relative motion is SpurGearMesh's in SI wherever the pinion's speed stays constant.
    dropped : dict
        What SpurGearMesh cannot represent: the phases of stiffness harmonics 2 and 3 relative to the first
        (``psi_2``, ``psi_3``, rad; SpurGearMesh's k(t) has none) and harmonics 4 and 5 (``s_4``, ``s_5``).
        Neither ``params`` nor ``pair`` carries them.
    factors : dict
        The engineering quantities that map linearly to one dimensionless parameter (eq. 26), as
        quantity → (parameter, factor): ``speed`` (pinion, rad/s) → ω_h = z1·speed/ω₀; ``torque`` (wheel,
        N m) → F_m = torque/(r_b2·k_m·b_c); ``error`` (transmission-error amplitude, m) → F_h = e_a/b_c;
        ``backlash`` (nominal 2b, m) → b = backlash/(2 b_c); ``dT`` (K) → dT. :meth:`model_value`,
        :meth:`engineering_value` and :meth:`at` use them.
    """

    params: dict[str, float]
    scales: Scales
    pair: dict[str, float]
    dropped: dict[str, float]
    factors: dict[str, tuple[str, float]] = field(default_factory=dict)

    def model_value(self, quantity: str, value: float | np.ndarray) -> tuple[str, float | np.ndarray]:
        """Return the SpurGearMesh parameter of an engineering quantity and its value(s) there.

        Parameters
        ----------
        quantity : str
            A key of :attr:`factors` (``"speed"``, ``"torque"``, ``"error"``, ``"backlash"``, ``"dT"``).
        value : float or ndarray
            Its engineering value(s), SI.

        Returns
        -------
        name : str
            The SpurGearMesh parameter it maps to.
        value : float or ndarray
            The parameter's value(s).

        Raises
        ------
        KeyError
            A quantity not in :attr:`factors`.
        """
        if quantity not in self.factors:
            raise KeyError(f"{quantity!r} is not an engineering quantity of this gear: use one of "
                           f"{', '.join(self.factors)}")
        name, f = self.factors[quantity]
        return name, np.asarray(value, dtype=float) * f if np.ndim(value) else float(value) * f

    def engineering_value(self, quantity: str, value: float | np.ndarray) -> float | np.ndarray:
        """Return the engineering value(s) of ``quantity`` for its parameter's dimensionless value(s).

        Parameters
        ----------
        quantity : str
            A key of :attr:`factors`.
        value : float or ndarray
            The dimensionless value(s) of its parameter.

        Returns
        -------
        float or ndarray
            The engineering value(s), SI.

        Raises
        ------
        KeyError
            A quantity not in :attr:`factors`.
        """
        if quantity not in self.factors:
            raise KeyError(f"{quantity!r} is not an engineering quantity of this gear: use one of "
                           f"{', '.join(self.factors)}")
        f = self.factors[quantity][1]
        return np.asarray(value, dtype=float) / f if np.ndim(value) else float(value) / f

    def tolerances(self, grade: int | None = None, backlash: tuple[float, float] | None = None,
                   dT: tuple[float, float] | None = None, edition: int = 2013) -> dict[str, Distribution]:  # noqa: N803
        """Return the uncertain inputs of a gear built to tolerances, as distributions of SpurGearMesh parameters.

        Assumptions (stated, not from the paper): the amplitude e_a of the first harmonic of the transmission
        error is the pinion's single pitch deviation, uniform on [0, f_pt] with f_pt the ISO 1328-1 tolerance
        of ``grade`` at the pinion's module and reference diameter (:func:`single_pitch_tolerance`), so F_h =
        e_a / b_c is uniform on [0, f_pt / b_c]; the backlash is uniform on nominal ± tolerance, b = backlash
        / (2 b_c); the temperature rise is uniform on its range.

        Parameters
        ----------
        grade : int, optional
            Accuracy grade of the transmission error (None: F_h stays as it is).
        backlash : (nominal, tolerance), optional
            Backlash 2b on the line of action and its ± tolerance (m).
        dT : (lo, hi), optional
            Range of the temperature rise (K).
        edition : int
            ISO 1328-1 edition (2013 or 1995).

        Returns
        -------
        dict
            Parameter name (``F_h``, ``b``, ``dT``) →
            :class:`~gearfmu.analysis.probability.uncertainty.Distribution`, for the inputs given.
        """
        out: dict[str, Distribution] = {}
        if grade is not None:
            z1 = self.params[MESH.z1]
            f = single_pitch_tolerance(self.params[MESH.module], self.params[MESH.module] * z1, grade, edition)
            out[MESH.F_h] = Distribution.uniform(0.0, f * self.factors["error"][1])
        if backlash is not None:
            nominal, tol = backlash
            if not (tol > 0 and nominal - tol >= 0):
                raise ValueError(f"backlash {nominal!r} ± {tol!r}: the tolerance must be > 0 and below the nominal")
            k = self.factors[PAIR.backlash][1]
            out[MESH.b] = Distribution.uniform((nominal - tol) * k, (nominal + tol) * k)
        if dT is not None:
            out[MESH.dT] = Distribution.uniform(*dT)
        return out

    def at(self, **quantities: float) -> dict[str, float]:
        """Return :attr:`params` at another operating point, e.g. ``gp.at(speed=200.0, torque=40.0, dT=60.0)``.

        Only the parameters the quantities map to change (the mesh stiffness, damping and the time origin
        stay those of the gear; the initial velocity is the nominal one at the first speed).

        Parameters
        ----------
        **quantities : float
            Engineering quantities by name (keys of :attr:`factors`), SI.

        Returns
        -------
        dict
            SpurGearMesh parameters, as :attr:`params`.
        """
        p = dict(self.params)
        for q, v in quantities.items():
            name, value = self.model_value(q, v)
            p[name] = float(value)  # type: ignore[arg-type]
        return p


def single_pitch_tolerance(module: float, diameter: float, grade: int, edition: int = 2013) -> float:
    """Return the single pitch tolerance of ISO 1328-1 for an accuracy grade (m).

    Parameters
    ----------
    module, diameter : float
        Normal module and reference diameter (m).
    grade : int
        Accuracy grade (flank tolerance class): 1 … 11 in the 2013 edition, 0 … 12 in the 1995 one.
    edition : int
        2013: ISO 1328-1:2013, f_pT = (0.001 d + 0.4 m_n + 5) · √2^(A − 5) µm (d, m_n in mm), unrounded;
        1995: ISO 1328-1:1995, f_pt = (0.3 (m + 0.4 √d) + 4) · 2^((Q − 5)/2) µm, without the edition's
        rounding of tabulated values. The two differ (for m = 5 mm, d = 100 mm, grade 6: 10.04 and 9.48 µm).

    Returns
    -------
    float
        The tolerance (m).

    Raises
    ------
    ValueError
        An edition other than 1995 or 2013, a grade outside its range, a non-positive module or diameter.
    """
    grades = {2013: (1, 11), 1995: (0, 12)}
    if edition not in grades:
        raise ValueError(f"edition = {edition!r} is invalid: ISO 1328-1 editions 1995 and 2013 are known")
    lo, hi = grades[edition]
    if not (lo <= grade <= hi):
        raise ValueError(f"grade = {grade!r} is invalid for ISO 1328-1:{edition}: use {lo} … {hi}")
    if not (module > 0 and diameter > 0):
        raise ValueError(f"module = {module!r}, diameter = {diameter!r}: both must be > 0 (m)")
    m, d = module * 1e3, diameter * 1e3
    if edition == 2013:
        um = (0.001 * d + 0.4 * m + 5.0) * np.sqrt(2.0) ** (grade - 5)
    else:
        um = (0.3 * (m + 0.4 * np.sqrt(d)) + 4.0) * 2.0 ** ((grade - 5) / 2)
    return float(um * 1e-6)


def gear_parameters(pair: GearPair, I1: float, I2: float, speed: float, torque: float, b_c: float,  # noqa: N803
                    error: float = 0.0, *, backlash: float = 2e-4, xi: float = 0.05, gamma: float = 1.2e-5,
                    error_phase: float = 0.0, stiffness: MeshStiffness | None = None) -> GearParameters:
    """Return the SpurGearMesh parameters of a real gear pair at an operating point (eq. 26).

    The pinion turns at ``speed`` and the wheel carries the load ``torque``; the pinion's driving torque
    balances it (speed constant on average). SpurGearMesh assumes a constant mesh frequency z1·speed: its
    solution equals SpurGearPair's relative motion exactly for a pinion of infinite inertia, and closely
    wherever the speed fluctuation is small.

    Parameters
    ----------
    pair : GearPair
        The gear geometry and material (SI).
    I1, I2 : float
        Moments of inertia of pinion and wheel (kg m²).
    speed : float
        Pinion speed (rad/s), > 0.
    torque : float
        Load torque on the wheel (N m).
    b_c : float
        Length scale of the dimensionless deflection (m), > 0.
    error : float
        Amplitude of the static transmission error e_a (m).
    backlash : float
        Nominal (cold) backlash 2b on the line of action (m).
    xi : float
        Mesh damping ratio.
    gamma : float
        Linear thermal expansion coefficient (1/K).
    error_phase : float
        Phase psi_e of the transmission error e = e_a cos(z1 phi_1 + psi_e) (rad).
    stiffness : MeshStiffness, optional
        The mesh stiffness of ``pair`` (default: :func:`mesh_stiffness` of it).

    Returns
    -------
    GearParameters
        The parameters, the scales back to SI, the SpurGearPair equivalent and what was dropped.

    Raises
    ------
    ValueError
        A non-positive inertia, speed or length scale.
    """
    for name, value in (("I1", I1), ("I2", I2), ("speed", speed), (MESH.b_c, b_c)):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r} is invalid: it must be > 0")
    ms = stiffness if stiffness is not None else mesh_stiffness(pair)
    rb1, rb2 = pair.radii(pair.z1)["rb"], pair.radii(pair.z2)["rb"]
    m_e = float(I1 * I2 / (I1 * rb2**2 + I2 * rb1**2))
    w0 = float(np.sqrt(ms.k_m / m_e))
    amps, phases = ms.amplitudes, ms.phases
    params = {MESH.s: float(amps[0]), MESH.s2: float(amps[1]), MESH.s3: float(amps[2]), MESH.xi: float(xi),
              MESH.F_m: float(torque / (rb2 * ms.k_m * b_c)), MESH.F_h: error / b_c, MESH.omega_h: pair.z1 * speed / w0,
              MESH.b: backlash / (2 * b_c),
              MESH.module: pair.module, MESH.z1: float(pair.z1), MESH.z2: float(pair.z2), MESH.alpha: pair.alpha,
              MESH.gamma: gamma, MESH.b_c: b_c}
    # Time starts where the first stiffness harmonic peaks (SpurGearMesh's k(t) = 1 + s cos(omega_h t) + ...):
    # the mesh phase z1 phi_1 is shifted by psi_1, and the error's phase with it.
    psi_e = float(error_phase - phases[0])
    params[MESH.phi_h] = psi_e + np.pi / 2  # -e'' = e_a Omega^2 cos(Omega t + psi_e) = ... sin(... + pi/2)
    params[MESH.x0] = 0.0
    params[MESH.v0] = float(error * pair.z1 * speed * np.sin(psi_e) / (b_c * w0))  # nominal speeds: x' = -e'
    P = PAIR
    pair_params = {P.I_1: I1, P.I_2: I2, P.module: pair.module, P.z1: float(pair.z1), P.z2: float(pair.z2),
                   P.alpha: pair.alpha, P.k_m: ms.k_m, P.xi: xi, P.backlash: backlash, P.e_a: error, P.psi_e: psi_e,
                   P.gamma: gamma, P.w_1_0: speed, P.w_2_0: speed * rb1 / rb2, P.tau_1: torque * rb1 / rb2,
                   P.tau_2: torque}
    # SpurGearMesh's stiffness: three harmonics, each at phase 0 (the first by the choice of time origin)
    amp = [float(a) for a in amps[:5]] + [0.0] * (5 - min(5, len(amps)))
    pair_params.update({name: (amp[i] if i < 3 else 0.0) for i, name in enumerate(P.harmonics)})
    dropped = {P.phases[1]: float(phases[1] - 2 * phases[0]), P.phases[2]: float(phases[2] - 3 * phases[0]),
               P.harmonics[3]: amp[3], P.harmonics[4]: amp[4]}
    factors = {"speed": (MESH.omega_h, pair.z1 / w0), "torque": (MESH.F_m, 1.0 / (rb2 * ms.k_m * b_c)),
               "error": (MESH.F_h, 1.0 / b_c), PAIR.backlash: (MESH.b, 1.0 / (2 * b_c)), MESH.dT: (MESH.dT, 1.0)}
    return GearParameters(params, Scales(w0, m_e, b_c, ms.k_m), pair_params, dropped, factors)
