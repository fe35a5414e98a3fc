"""Linear analysis of the whole towed system about its steady tow.

Linearises the towed system of a scenario (:func:`tow_drake.scenarios.linearize_tow_system`,
the cable in its continuous mode: the scenario is run with ``cable_time_step=0.0`` and
``runge_kutta3``) and writes into ``--output-dir``:

- ``modes.md``: the mode table (eigenvalues, frequencies in Hz and rad/s, damping ratios,
  named modes) and the checks against independent estimates: the taut-cable case
  through the same assembly (string and rod), the coupled cable's lowest axial mode
  against a rod with the towfish as end mass, and the lowest lateral pendulum mode of
  cable and towfish against a drag-dominated string estimate (derived below);
- ``bode_towfish_depth.png``: towfish depth / towfish depth command;
- ``mode_shapes.png``: the cable's node displacements of named modes on the steady shape;
- ``stability_map.png``: over tow speed 1-4 m/s and cable length 100-1000 m, the
  closed loop's slowest decay rate and the smallest damping ratio of its oscillatory
  modes below 2 Hz (cable axial and breathing modes excepted: structural modes whose
  damping is the cable's own), each cable in elements of at most
  :data:`MAP_MAX_ELEMENT_LENGTH` (and no fewer than the scenario's; see "Resolution of
  the stability map");
- ``summary.json``: the key figures, margins and the linearisation times (20 and 80
  elements, median of three).

Margins: the towfish depth loop is broken at the towfish's elevator command
(``break_loop="towfish_elevator"``): the connection controller -> towfish elevator is cut,
the towfish's elevator command is the input and the controller's elevator command the
output, every other loop closed; ``L(s) = -G(s)`` (closing ``injected = controller`` is
the original connection) and ``control.margin`` gives the gain and phase margins from
its frequency response (an FRD on 2000 frequencies, the model's 272 states being too
many for a transfer function).

Independent estimate of the lowest lateral pendulum mode: the cable between the towing
vehicle and the towfish as a string of tension T(s) in the normal drag of the tow, its
lateral displacement y(s, t) out of the plane of the tow obeying (inertia neglected:
the mode is overdamped) ``c_n (dy/dt - U_t dy/ds) = T d2y/ds2`` with the linearised normal
drag ``c_n = 0.5 rho d C_n U_n`` per metre (U_n, U_t the flow's normal and tangential
components on the steady shape) and y = 0 at both ends; with the coefficients averaged
along the cable this is an advection-diffusion problem whose slowest mode decays at
``lambda_1 = -[T (pi/L)^2 + (c_n U_t)^2 / (4 T)] / c_n``.

Resolution of the stability map: a cell is converged when halving its element length
changes no stability verdict and moves the slowest decay rate by less than 3 %. With a
fixed 20 elements the long cables are not: at 500 m (25 m elements) the map showed an
unstable first in-plane cable mode at 3 m/s and an unstable breathing (gradient-only)
mode at 4 m/s, at 1000 m (50 m elements) unstable pendulum, breathing and kiting modes
from 2 m/s; every one of them is an artefact of the element length. With 25 m elements
the same ones appear on the 100 m and 250 m cables at 3-4 m/s, and with 12.5 m
elements none is left on any cable: the whole map is stable, and halving to 6.25 m
(160 elements at 1000 m) keeps every verdict and moves the slowest decay rate by at
most 2.5 % (the 100 m cable at 2 m/s; below 1 % from 250 m on). Hence
:data:`MAP_MAX_ELEMENT_LENGTH` = 12.5 m with at least the scenario's 20 elements
(:func:`map_num_elements`). The smallest damping ratio, the towing vehicle's roll
(0.005-0.02), converges more slowly: each halving raises it by up to 0.0005.

``--quick`` uses a 2x2 stability map and one timing repeat.
"""

import argparse
import dataclasses
import math
import statistics
import sys
import time
from pathlib import Path

import _single_thread  # noqa: F401  (first: one thread per numerical library)
import control
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from tow_drake import Scenario
from tow_drake._validation import require_positive
from tow_drake.cable import AncfCable
from tow_drake.io.results import write_results
from tow_drake.linearization import linearize_diagram, modal_analysis
from tow_drake.params import WaterParams
from tow_drake.scenarios import Schedule, linearize_tow_system, steady_tow_system

SPEEDS = (1.0, 2.0, 3.0, 4.0)  # (m/s)
LENGTHS = (100.0, 250.0, 500.0, 1000.0)  # (m)
QUICK_SPEEDS, QUICK_LENGTHS = (1.0, 4.0), (100.0, 1000.0)
STRUCTURAL = ("cable axial", "cable breathing (gradient only)")
MAP_CUTOFF_HZ = 2.0
MAP_MAX_ELEMENT_LENGTH = 12.5  # (m) longest cable element in the stability map (docstring)


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=Path, default=None, help="scenario YAML")
    parser.add_argument(
        "--output-dir", type=Path, default=Path("output/linear_analysis"), help="results folder"
    )
    parser.add_argument("--quick", action="store_true", help="2x2 stability map, one timing")
    return parser.parse_args(argv)


def continuous(scenario: Scenario) -> Scenario:
    """The scenario with the continuous cable the linearisation uses."""
    return dataclasses.replace(scenario, cable_time_step=0.0, integrator="runge_kutta3")


# ---------------------------------------------------------------------------- references
def taut_cable_check() -> list[dict]:
    """Case 3 through the same assembly: the cable's families against string and rod."""
    water = WaterParams(density=0.0, gravity=0.0)
    cable_params = Scenario().cable_params
    builder = DiagramBuilder()
    cable = builder.AddNamedSystem("cable", AncfCable(cable_params, 20, water, time_step=0.0))
    tension = 1.0e4
    strain = tension / cable.model.axial_stiffness
    end_b = np.array([cable_params.length * (1 + strain), 0.0, 0.0])
    for name, position in (("end_a", np.zeros(3)), ("end_b", end_b)):
        source = builder.AddSystem(ConstantVectorSource(np.concatenate([position, np.zeros(3)])))
        builder.Connect(source.get_output_port(), cable.GetInputPort(f"{name}_kinematics"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    cable.set_straight(cable.GetMyMutableContextFromRoot(context), np.zeros(3), end_b)
    modes = modal_analysis(linearize_diagram(diagram, context, inputs=[], outputs=[])[0])
    length, mu, ei = cable_params.length, cable.model.mass_per_length, cable.model.bending_stiffness
    rows = []
    for k, mode in enumerate(modes.family("cable transverse out-of-plane")[:3], start=1):
        string = (
            k
            / (2 * length)
            * math.sqrt(tension / mu)
            * math.sqrt(1 + k**2 * math.pi**2 * ei / (tension * length**2))
            / math.sqrt(1 + strain)
        )
        rows.append(
            {
                "mode": mode.label,
                "ours_hz": mode.natural_frequency_hz,
                "reference_hz": string,
                "reference": "stretched string with bending",
            }
        )
    rod = math.sqrt(cable.model.axial_stiffness / mu) / (2 * length)
    axial = modes.family("cable axial")[0]
    rows.append(
        {
            "mode": axial.label,
            "ours_hz": axial.natural_frequency_hz,
            "reference_hz": rod,
            "reference": "fixed-fixed rod",
        }
    )
    return rows


def rod_with_end_mass(system, statics) -> dict:
    """The lowest axial frequency of a rod fixed at the towing vehicle with the towfish
    (its mass and surge added mass) at its end: x tan x = mu L / m (Hz)."""
    from scipy.optimize import brentq

    cable = system.cable
    mu, ea, length = cable.model.mass_per_length, cable.model.axial_stiffness, cable.params.length
    fish = system.towfish
    mass = fish.params.mass + fish.hull.added_mass[0, 0]
    ratio = mu * length / mass
    x = brentq(lambda x: x * math.tan(x) - ratio, 1e-9, math.pi / 2 - 1e-9)
    return {"mass_kg": mass, "frequency_hz": x / length * math.sqrt(ea / mu) / (2 * math.pi)}


def lateral_string_estimate(system, context, statics) -> dict:
    """The drag-dominated string estimate of the slowest lateral mode (module docstring)."""
    cable = system.cable
    water = cable.water
    q, _ = cable.get_coordinates(cable.GetMyContextFromRoot(context))
    nodes = q.reshape(-1, 6)
    tangents = nodes[:, 3:6] / np.linalg.norm(nodes[:, 3:6], axis=1)[:, None]
    flow = -statics.velocity  # the water past the cable in the moving frame
    speed = np.linalg.norm(flow)
    tangential = np.abs(tangents @ flow)
    normal = np.sqrt(np.maximum(speed**2 - tangential**2, 0.0))
    forces = np.linalg.norm(statics.towing_force), np.linalg.norm(statics.towfish_force)
    tension = float(np.mean(forces))
    p = cable.params
    c_n = float(np.mean(0.5 * water.density * p.diameter * p.normal_drag_coefficient * normal))
    u_t = float(np.mean(tangential))
    length = p.length
    rate = -(tension * (math.pi / length) ** 2 + (c_n * u_t) ** 2 / (4 * tension)) / c_n
    return {
        "mean_tension_n": tension,
        "normal_drag_per_length_n_s_m2": c_n,
        "mean_tangential_flow_m_s": u_t,
        "decay_rate_1_s": rate,
    }


# ---------------------------------------------------------------------------- pieces
def frequency_response(model, frequencies):
    """Complex response of a SISO LinearModel at ``frequencies`` (rad/s)."""
    a, b, c, d = model.A, model.B[:, 0], model.C[0], model.D[0, 0]
    n = a.shape[0]
    return np.array([c @ np.linalg.solve(1j * w * np.eye(n) - a, b) + d for w in frequencies])


def margins(scenario: Scenario, system, context) -> dict:
    model = linearize_tow_system(
        system,
        context,
        inputs=["towfish_elevator_injected"],
        outputs=["towfish_elevator_controller"],
        break_loop="towfish_elevator",
    ).without_neutral_modes()
    frequencies = np.logspace(-4, 2, 2000)
    loop = -frequency_response(model, frequencies)
    gm, pm, wcg, wcp = control.margin(control.frd(loop, frequencies))
    open_poles = np.linalg.eigvals(model.A)
    return {
        "gain_margin": float(gm) if np.isfinite(gm) else None,
        "gain_margin_db": float(20 * np.log10(gm)) if np.isfinite(gm) and gm > 0 else None,
        "phase_margin_deg": float(pm) if np.isfinite(pm) else None,
        "phase_crossover_rad_s": float(wcg) if np.isfinite(wcg) else None,
        "gain_crossover_rad_s": float(wcp) if np.isfinite(wcp) else None,
        "open_loop_unstable_poles": int(np.sum(open_poles.real > 1e-9)),
        "break": "towfish elevator command (controller -> towfish), L = -G",
    }


def bode_plot(model, path: Path) -> None:
    frequencies = np.logspace(-4, 1, 600)
    response = frequency_response(model, frequencies)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax1.semilogx(frequencies, 20 * np.log10(np.abs(response)))
    ax1.set_ylabel("|towfish depth / command| (dB)")
    ax2.semilogx(frequencies, np.degrees(np.unwrap(np.angle(response))))
    ax2.set_ylabel("phase (deg)")
    ax2.set_xlabel("frequency (rad/s)")
    ax1.set_title("Towfish depth / towfish depth command (linearised closed loop)")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def mode_shape_plot(model, modes, path: Path) -> list[str]:
    index = {name: i for i, name in enumerate(model.state_names)}
    nodes = sorted(
        {
            int(n.split("node")[1].split(".")[0])
            for n in model.state_names
            if n.startswith("cable.node")
        }
    )
    shape = np.array(
        [
            [
                model.x0[index[f"cable.node{k}.{c}"]] if f"cable.node{k}.{c}" in index else np.nan
                for c in ("x", "y", "z")
            ]
            for k in nodes
        ]
    )
    chosen = []
    for family in (
        "towfish pendulum (in-plane)",
        "towfish kiting (out-of-plane)",
        "cable transverse in-plane",
        "cable transverse out-of-plane",
        "cable axial",
    ):
        found = modes.family(family)
        if found:
            chosen.append(found[0])
    fig, axes = plt.subplots(len(chosen), 2, figsize=(11, 2.4 * len(chosen)), squeeze=False)
    for row, mode in zip(axes, chosen, strict=True):
        displacement = np.array(
            [
                [
                    mode.vector[index[f"cable.node{k}.{c}"]]
                    if f"cable.node{k}.{c}" in index
                    else 0.0
                    for c in ("x", "y", "z")
                ]
                for k in nodes
            ]
        )
        phase = np.exp(-1j * np.angle(displacement.flat[np.argmax(np.abs(displacement))]))
        real = (displacement * phase).real
        real = real / max(np.max(np.abs(real)), 1e-30) * 15.0  # 15 m at the largest
        base = np.nan_to_num(shape)
        for ax, (i, j, label) in zip(row, ((0, 2, "down (m)"), (0, 1, "east (m)")), strict=True):
            ax.plot(base[:, i], base[:, j], "k-", lw=1, label="steady shape")
            ax.plot(base[:, i] + real[:, i], base[:, j] + real[:, j], "C1.-", label="mode")
            ax.set_ylabel(label)
            if j == 2:
                ax.invert_yaxis()
        row[0].set_title(
            f"{mode.label}: f_n {mode.natural_frequency_hz:.4g} Hz, zeta {mode.damping_ratio:.3f}",
            fontsize=9,
        )
    axes[-1, 0].set_xlabel("north (m)")
    axes[-1, 1].set_xlabel("north (m)")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [mode.label for mode in chosen]


def map_num_elements(length: float, minimum: int) -> int:
    """Cable elements of a stability-map cell: at most :data:`MAP_MAX_ELEMENT_LENGTH` long.

    Parameters
    ----------
    length : float
        Cable length (m), > 0.
    minimum : int
        The fewest elements (the scenario's own number), >= 1.

    Returns
    -------
    int
        ``max(minimum, ceil(length / MAP_MAX_ELEMENT_LENGTH))``.
    """
    length = require_positive("length", length, "m")
    if isinstance(minimum, bool) or not isinstance(minimum, int) or minimum < 1:
        raise ValueError(f"minimum must be an integer in [1, inf) elements, got {minimum!r}")
    return max(minimum, math.ceil(length / MAP_MAX_ELEMENT_LENGTH))


def stability_map(base: Scenario, speeds, lengths) -> list[dict]:
    rows = []
    for length in lengths:
        elements = map_num_elements(length, base.num_elements)
        for speed in speeds:
            scenario = dataclasses.replace(
                base,
                tow_speed=speed,
                cable=dataclasses.replace(base.cable, length=length),
                speed=None,
                num_elements=elements,
            )
            row = {"tow_speed_m_s": speed, "cable_length_m": length, "num_elements": elements}
            try:
                _, system, context = steady_tow_system(scenario)
                model = linearize_tow_system(system, context)
            except ValueError as error:
                row["error"] = str(error).splitlines()[0][:200]
                rows.append(row)
                continue
            modes = modal_analysis(model)
            slowest = modes.least_damped()
            pool = [
                m
                for m in modes.modes
                if m.oscillatory
                and m.name not in STRUCTURAL
                and not m.name.startswith("neutral")
                and m.natural_frequency_hz < MAP_CUTOFF_HZ
            ]
            weakest = min(pool, key=lambda m: m.damping_ratio) if pool else None
            row.update(
                stable=bool(
                    all(
                        m.eigenvalue.real < 0
                        for m in modes.modes
                        if not m.name.startswith("neutral")
                    )
                ),
                slowest_mode=slowest.label,
                slowest_decay_rate_1_s=float(slowest.eigenvalue.real),
                least_damped_mode=weakest.label if weakest else None,
                least_damping_ratio=float(weakest.damping_ratio) if weakest else None,
            )
            rows.append(row)
    return rows


def map_plot(rows, speeds, lengths, path: Path) -> None:
    grid = {(r["cable_length_m"], r["tow_speed_m_s"]): r for r in rows}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, title in (
        (axes[0], "least_damping_ratio", "smallest damping ratio (oscillatory, < 2 Hz)"),
        (axes[1], "slowest_decay_rate_1_s", "largest real part (1/s)"),
    ):
        values = np.array(
            [
                [grid[(length, speed)].get(key, np.nan) or np.nan for speed in speeds]
                for length in lengths
            ],
            dtype=float,
        )
        image = ax.pcolormesh(speeds, lengths, values, shading="nearest", cmap="viridis")
        fig.colorbar(image, ax=ax)
        for (length, speed), row in grid.items():
            text = "n/a" if "error" in row else f"{row.get(key, float('nan')):.3g}"
            ax.text(speed, length, text, ha="center", va="center", fontsize=8, color="w")
        ax.set_xlabel("tow speed (m/s)")
        ax.set_ylabel(f"cable length (m), elements <= {MAP_MAX_ELEMENT_LENGTH:g} m")
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def benchmark(base: Scenario, repeats: int) -> dict:
    times = {}
    for elements in (20, 80):
        scenario = dataclasses.replace(base, num_elements=elements)
        _, system, context = steady_tow_system(scenario)
        samples = []
        for _ in range(repeats):
            start = time.perf_counter()
            model = linearize_tow_system(system, context)
            samples.append(time.perf_counter() - start)
        times[f"{elements}_elements"] = {
            "states": model.num_states,
            "median_s": statistics.median(samples),
            "samples_s": samples,
        }
    return times


# ---------------------------------------------------------------------------- main
def main(argv=None) -> dict:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.scenario is not None:
        base = Scenario.from_yaml(args.scenario)
    else:
        base = Scenario(heading=Schedule.constant(0.0))
    base = continuous(base)
    statics, system, context = steady_tow_system(base)
    inputs = [
        "towing_speed_command",
        "towing_heading_command",
        "towing_depth_command",
        "towfish_depth_command",
        "current_north",
        "current_east",
        "towfish_tow_force_down",
        "towing_tow_force_north",
    ]
    outputs = [
        "towfish_depth",
        "towfish_pitch",
        "towfish_heading",
        "towfish_cross_track",
        "towing_tension",
        "towfish_tension",
    ]
    model = linearize_tow_system(system, context, inputs=inputs, outputs=outputs)
    modes = modal_analysis(model)
    eigen_neutral = [m for m in modes.modes if m.name.startswith("neutral")]
    stable = all(m.eigenvalue.real < 0 for m in modes.modes if not m.name.startswith("neutral"))

    taut = taut_cable_check()
    rod = rod_with_end_mass(system, statics)
    axial = modes.family("cable axial")[0]
    lateral = lateral_string_estimate(system, context, statics)
    lowest_lateral = modes.family("cable transverse out-of-plane")[0]
    estimates = [
        *[{**row, "relative_error": row["ours_hz"] / row["reference_hz"] - 1.0} for row in taut],
        {
            "mode": f"{axial.label} (coupled)",
            "ours_hz": axial.natural_frequency_hz,
            "reference_hz": rod["frequency_hz"],
            "reference": (
                f"rod fixed at the towing vehicle, towfish {rod['mass_kg']:.0f} kg at its end"
            ),
            "relative_error": axial.natural_frequency_hz / rod["frequency_hz"] - 1.0,
        },
        {
            "mode": f"{lowest_lateral.label} (coupled, lateral pendulum of cable and towfish)",
            "ours_decay_rate_1_s": float(lowest_lateral.eigenvalue.real),
            "reference_decay_rate_1_s": lateral["decay_rate_1_s"],
            "reference": "drag-dominated string, advection-diffusion (module docstring)",
            "relative_error": float(lowest_lateral.eigenvalue.real) / lateral["decay_rate_1_s"]
            - 1.0,
        },
    ]
    loop = margins(base, system, context)
    depth_model = model.select(["towfish_depth_command"], ["towfish_depth"]).without_neutral_modes()
    speeds, lengths = (QUICK_SPEEDS, QUICK_LENGTHS) if args.quick else (SPEEDS, LENGTHS)
    grid = stability_map(base, speeds, lengths)
    timing = benchmark(base, 1 if args.quick else 3)

    def write_modes(path: Path) -> None:
        lines = [
            "# Modes of the linearised towed system\n",
            f"Scenario: tow speed {base.tow_speed} m/s, {base.num_elements} elements, cable "
            f"{base.cable_params.length} m; {model.num_states} states. "
            + " ".join(model.notes)
            + "\n",
            f"Closed loop stable (but for the neutral modes): {stable}. Neutral modes: "
            + ", ".join(f"{m.label} (|lambda| {abs(m.eigenvalue):.1e} 1/s)" for m in eigen_neutral)
            + "\n",
            "## The first three modes of each family\n",
            modes.table(families_first=3),
            "## Against independent estimates\n",
            "| mode | ours | reference | relative error | reference model |",
            "| --- | --- | --- | --- | --- |",
        ]
        for row in estimates:
            if "ours_hz" in row:
                lines.append(
                    f"| {row['mode']} | {row['ours_hz']:.6g} Hz | {row['reference_hz']:.6g} Hz | "
                    f"{row['relative_error']:.2e} | {row['reference']} |"
                )
            else:
                lines.append(
                    f"| {row['mode']} | {row['ours_decay_rate_1_s']:.4g} 1/s | "
                    f"{row['reference_decay_rate_1_s']:.4g} 1/s | {row['relative_error']:.2f} | "
                    f"{row['reference']} |"
                )
        lines += [
            "",
            "## Towfish depth loop, broken at the towfish's elevator command\n",
            "\n".join(f"- {k}: {v}" for k, v in loop.items()),
            "",
            "## All modes below 1 Hz\n",
            modes.table(max_rows=sum(m.natural_frequency_hz < 1.0 for m in modes.modes)),
        ]
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")

    shapes: list[str] = []

    def write_shapes(path: Path) -> None:
        shapes.extend(mode_shape_plot(model, modes, path))

    summary = {
        "scenario": {
            "tow_speed_m_s": base.tow_speed,
            "num_elements": base.num_elements,
            "cable_length_m": base.cable_params.length,
        },
        "num_states": model.num_states,
        "closed_loop_stable": stable,
        "neutral_modes": [m.label for m in eigen_neutral],
        "modes": [m.as_dict() for m in modes.modes if m.order <= 3],
        "estimates": estimates,
        "margins": loop,
        "towfish_depth_dc_gain": float(np.real(frequency_response(depth_model, [1e-6])[0])),
        "stability_map": grid,
        "stability_map_max_element_length_m": MAP_MAX_ELEMENT_LENGTH,
        "linearisation_time": timing,
        "notes": model.notes,
    }
    write_results(
        args.output_dir,
        {
            "modes.md": write_modes,
            "bode_towfish_depth.png": lambda p: bode_plot(depth_model, p),
            "mode_shapes.png": write_shapes,
            "stability_map.png": lambda p: map_plot(grid, speeds, lengths, p),
        },
        summary,
    )
    return summary


if __name__ == "__main__":
    main()
