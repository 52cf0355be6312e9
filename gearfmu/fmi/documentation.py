"""The documentation every FMU carries: ``documentation/index.html`` and ``documentation/licenses/``.

The page is generated at build time from the model description that the C variable table wrote (every variable
with causality, variability, unit, start value, range and meaning; the default experiment; the model's version
and instantiation token), together with a short account of each model kept here: what it is, its equations in
words and symbols, how the FMU integrates them and where that has limits, and how to cite it. FMI 2.0 §2.4 and
FMI 3.0 §2.5 name ``documentation/index.html`` as the entry point and ``documentation/licenses/`` as the place
of the licence texts.
"""

from __future__ import annotations

import html
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from .model import Model, Variable

__all__ = ["ABOUT", "VARIABLE_COLUMNS", "About", "documentation_page", "variable_rows"]


@dataclass(frozen=True)
class About:
    """What a model is, beyond its variable table.

    Attributes
    ----------
    summary : str
        One paragraph: what the model represents and how it is meant to be connected.
    equations : tuple of str
        The model's equations, one per line, in plain text with Unicode symbols.
    words : str
        The equations in words: what each term means.
    integration : str
        How the FMU advances them, and the limits of that (work limit, refused steps, tolerances).
    """

    summary: str
    equations: tuple[str, ...]
    words: str
    integration: str


_PAPER = ("“Nonlinear dynamics analysis of multifactor low-speed heavy-load gear system with temperature effect "
          "considered”")

ABOUT: dict[str, About] = {
    "SpurGearMesh": About(
        summary="The dimensionless torsional model of a spur gear pair with time-varying mesh stiffness, "
                "transmission-error excitation and a backlash that shrinks as the gears heat up: eq. (27) of "
                + _PAPER + ", with the thermal backlash of its eq. (6). Dimensionless time t = ω₀·t̄; the "
                "temperature rise is an input that may change between communication steps.",
        equations=(
            "x'' + 2ξ x' + k(t) f'(x) = F_m + F_h ω_h² sin(ω_h t + φ_h)",
            "k(t) = 1 + s cos(ω_h t) + s2 cos(2 ω_h t) + s3 cos(3 ω_h t)",
            "f'(x) = x − b'  (x > b'),   0  (|x| ≤ b'),   x + b'  (x < −b')",
            "b' = b − Δb₁ / (2 b_c),   Δb₁ = ΔT γ (1 + ΔT γ) m π + m ΔT γ (z1 + z2) sin α / 2",
        ),
        words="x is the dynamic transmission error along the line of action in units of the characteristic "
              "length b_c, ξ the mesh damping ratio, k(t) the mesh stiffness relative to its mean with harmonics "
              "s, s2, s3, F_m the mean load and F_h the transmission-error excitation at the mesh frequency ω_h. "
              "f' is the dead zone of the backlash: the teeth touch on the drive flank for x > b' and on the "
              "back flank for x < −b'. Thermal expansion (linear coefficient γ, module m, tooth numbers z1, z2, "
              "pressure angle α) closes the backlash by Δb₁ at the temperature rise ΔT.",
        integration="method = 0 (default): semi-analytic. Between contact switchings eq. (27) is linear in each "
                    "region, so each forcing period is split into N ≥ 16 sub-intervals whose solution maps "
                    "(Taylor series, built once per parameter set) advance the state, the tangent vectors and "
                    "the state-transition matrix exactly; switchings are located by a rigorous no-crossing test "
                    "and Bernstein root isolation. method = 1: DOP853 with error control (rtol, atol) and "
                    "contact-event location. Either way no step straddles a kink. A doStep takes at most "
                    "max_steps_per_call pieces and answers Discard at the time reached beyond that (FMI 3.0 "
                    "with earlyReturnAllowed: OK with earlyReturn); |x| > x_max is unbounded motion (Discard). "
                    "A step ending beyond ~1.8·10¹⁵ time units of the semi-analytic grid is a Discard at the time "
                    "reached. The outputs x_lo, x_hi, stm_* and the Lyapunov sums are computed over the last "
                    "doStep by the FMU's own integration.",
    ),
    "SpurGearPair": About(
        summary="A dimensional, torque-driven spur gear pair in SI units: the pinion and wheel inertias on "
                "the line of action, mesh stiffness and transmission error following the pinion angle, thermal "
                "backlash and mesh power loss (eq. (15) of " + _PAPER + "). Torques and the temperature rise "
                "are inputs; the angles, speeds, mesh force and power loss are outputs.",
        equations=(
            "I1 φ1'' = τ1 − r_b1 F,   I2 φ2'' = τ2 + r_b2 F",
            "q = r_b1 φ1 − r_b2 φ2,   x = q − e(φ1)",
            "F = k(φ1) f'(x) + c_h x'",
            "k(φ1) = k_m [1 + Σᵢ sᵢ cos(i z1 φ1 + ψᵢ)],   e(φ1) = e_a cos(z1 φ1 + ψ_e)",
            "c_h = 2ξ √(k_m m_e),   m_e = I1 I2 / (I1 r_b2² + I2 r_b1²)",
            "P_loss = μ |F_elastic| (|ω1| + |ω2|) s̄",
        ),
        words="φ1, φ2 are the pinion and wheel angles, r_b1, r_b2 their base radii, q the relative displacement "
              "along the line of action and x the deflection after the static transmission error e. f' is the "
              "backlash dead zone of SpurGearMesh with the thermal half backlash b'; the damping c_h uses the "
              "equivalent mass m_e of eq. (26). The loss is an averaged sliding-friction model (s̄: mean distance "
              "of the contact from the pitch point over the path of contact).",
        integration="DOP853 with error control (rtol, atol) on φ1, ω1, q and its rate (q as a state of its own, so "
                    "error control acts on the µm-sized deflection, not on large angles), contact switching at "
                    "x = ±b' located and stepped to. A doStep takes at most max_steps_per_call steps and answers "
                    "Discard at the time reached beyond that.",
    ),
    "GearThermal": About(
        summary="A lumped thermal model of the gear bodies: one heat capacity heated by the mesh power loss and "
                "cooled by convection to ambient. Its temperature rise drives the thermal backlash of the mesh "
                "models.",
        equations=("C_th dT' = P_loss − hA dT",),
        words="dT is the temperature rise over ambient, C_th the heat capacity of the gear bodies, hA the "
              "convective conductance and P_loss the mesh power loss (an input).",
        integration="Solved exactly over each communication step with P_loss held at the value set before "
                    "it (an exponential relaxation towards P_loss / hA); no tolerance, no work limit.",
    ),
    "DriveTorques": About(
        summary="The motor and load torques of the drivetrain example as an FMU, so that any co-simulation "
                "engine can run the system: a ramped DC-motor line on the pinion and a load growing with the "
                "square of the wheel speed.",
        equations=("τ1 = ramp(t) τ_stall (1 − ω1 / ω_noload)", "τ2 = τ0 + c ω2 |ω2|"),
        words="ramp(t) rises linearly from 0 to 1 over the ramp time; τ_stall is the motor's stall torque and "
              "ω_noload its no-load speed; the load has a constant part τ0 and a quadratic part c.",
        integration="Algebraic: the outputs follow the inputs and the time directly.",
    ),
    "SpurGearMeshCoupling": About(
        summary="SpurGearPair's mesh without its inertias, for shafts, motors and loads that carry their own: "
                "pinion and wheel angles and speeds in, the reaction torques on the two shafts out, with the "
                "stiffness, transmission error, thermal backlash, damping and power loss of SpurGearPair (the same "
                "C code).",
        equations=(
            "x = r_b1 φ1 − r_b2 φ2 − e(φ1),   F = k(φ1) f'(x) + c_h x'",
            "τ1 = −r_b1 F̄,   τ2 = +r_b2 F̄,   F̄ = (1/h) ∫ F dt over the last communication step",
        ),
        words="The force of SpurGearPair's mesh law along the inputs' motion over a step; the torques are its "
              "step average, so the angular impulse each shaft receives is exactly the one the mesh force gave, "
              "in the ratio of the base radii. dte, contact, b_eff and k_mesh are instantaneous values.",
        integration="Over a step every input is extrapolated linearly with its order-1 derivative (FMI 2.0 "
                    "fmi2SetRealInputDerivatives; the angles' default derivative is their speed; FMI 3.0 has no "
                    "input derivatives: the angles follow the speeds, the speeds are held). The kinks where the "
                    "teeth meet or part are located by bisection and F is integrated piece by piece (5-point "
                    "Gauss–Legendre, ≤ 0.25 rad of mesh phase per piece). A step needing more than "
                    "max_steps_per_call pieces, or whose extrapolated dT would close the backlash, is refused "
                    "with Discard without advancing. The explicit coupling must resolve the mesh mode "
                    "(h ≪ 2/ω_n).",
    ),
    "Inertia": About(
        summary="A rigid shaft with its own moment of inertia, driven by two torques (for example a motor and "
                "the mesh reaction of SpurGearMeshCoupling).",
        equations=("J ω' = τ_a + τ_b,   φ' = ω",),
        words="J is the moment of inertia, τ_a and τ_b the two applied torques, φ and ω the shaft angle and "
              "speed; domega is the acceleration over the last step.",
        integration="Both torques are held over a step and the step is solved exactly (constant acceleration).",
    ),
}


#: The columns of a model's variable table, in the FMU's ``documentation/index.html`` and on the site.
VARIABLE_COLUMNS = ("name", "value reference", "causality", "variability", "type", "unit", "start", "min", "max",
                    "meaning")


def _cell(text: object) -> str:
    return f"<td>{html.escape(str(text))}</td>"


def _number(x: float | None) -> str:
    if x is None or (isinstance(x, float) and math.isinf(x)):
        return ""
    return f"{x:.10g}"


def _cells(v: Variable) -> tuple[str, ...]:
    start = _number(v.start) if v.settable else ""
    if v.type == "Boolean" and v.start is not None and v.settable:
        start = "true" if v.start else "false"
    return (v.name, str(v.value_reference), v.causality, v.variability, v.type, v.unit or "", start,
            _number(v.min), _number(v.max), v.description)


def variable_rows(model: Model) -> list[tuple[str, ...]]:
    """Return a model's variable table as text, one row per variable.

    The one source of the table in the FMU's ``documentation/index.html`` and of the site's model reference.

    Parameters
    ----------
    model : Model
        A model read from its model description (:meth:`Model.from_xml`).

    Returns
    -------
    list of tuple of str
        One tuple per variable, in value-reference order, with the fields :data:`VARIABLE_COLUMNS` names
        (empty strings where a variable has no unit, start value or bound).
    """
    return [_cells(v) for v in model.variables.values()]


def _row(cells: tuple[str, ...]) -> str:
    return "<tr>" + "".join(_cell(c) for c in cells) + "</tr>"


_STYLE = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
          "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}"
          "pre{background:#f4f4f4;padding:0.6em}")


def documentation_page(model_description: str, package_version: str) -> str:
    """Return ``documentation/index.html`` of an FMU.

    Parameters
    ----------
    model_description : str
        The text of the FMU's own ``modelDescription.xml``.
    package_version : str
        The gearfmu version that built the FMU (for the citation).

    Returns
    -------
    str
        A self-contained HTML page (no scripts, no external resources).
    """
    model = Model.from_xml(model_description)
    description = ET.fromstring(model_description).get("description", "")
    about = ABOUT[model.name]
    e = html.escape
    start, stop, step = model.experiment
    rows = "\n".join(_row(cells) for cells in variable_rows(model))
    equations = "\n".join(e(line) for line in about.equations)
    fmi = model.fmi_version
    header = "<tr>" + "".join(f"<th>{e(c)}</th>" for c in VARIABLE_COLUMNS[:6]) + "\n" + "".join(
        f"<th>{e(c)}</th>" for c in VARIABLE_COLUMNS[6:]) + "</tr>"
    cite = (f"{model.name} {model.version} (FMI {fmi} Co-Simulation), built by gearfmu {package_version} from C "
            f"sources, the gearfmu developers, MIT License. The model follows {_PAPER}; equation numbers above refer "
            "to that paper.")
    return f"""<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>{e(model.name)} {e(model.version)}</title><style>{_STYLE}</style></head>
<body>
<h1>{e(model.name)} {e(model.version)}</h1>
<p><em>{e(description)}</em></p>
<p>FMI {e(fmi)} Co-Simulation FMU with its C sources (<code>sources/</code>), built by gearfmu
{e(package_version)}. Instantiation token <code>{e(model.guid)}</code>.</p>
<h2>The model</h2>
<p>{e(about.summary)}</p>
<pre>{equations}</pre>
<p>{e(about.words)}</p>
<h2>Integration and its limits</h2>
<p>{e(about.integration)}</p>
<h2>Variables</h2>
<p>Every value a parameter or input may take is checked against its range; a value outside it is refused with a
message naming the variable, the value and the range, and changes nothing.</p>
<table>
{header}
{rows}
</table>
<h2>Default experiment</h2>
<p>Start time {_number(start)}, stop time {_number(stop)}, communication step {_number(step)}.</p>
<h2>How to cite</h2>
<p>{e(cite)}</p>
<h2>Licence</h2>
<p>MIT License: <a href="licenses/LICENSE.txt">licenses/LICENSE.txt</a>.</p>
</body>
</html>
"""
