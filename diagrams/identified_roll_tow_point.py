"""The identified discrete roll model at work in a Diagram beside continuous systems.

1. Identification: Drake simulates the linear LNG-carrier roll model under a JONSWAP
   beam sea; the roll moment and (2 % noisy) roll angle, sampled every 0.5 s, give a
   low-order model by :func:`tow_drake.sysid.ssest`.
2. Diagram: JONSWAP wave source (continuous, another seed) -> the identified model as a
   discrete ``LinearSystem`` (``model.to_drake()``, period 0.5 s) -> a continuous
   reconstruction filter (smooth roll angle and rate) -> :class:`tow_drake.sea.tow_point.
   TowPoint` (world position and velocity of a tow point on a lever arm above the roll
   axis: the form an ANCF cable end takes). The true continuous roll model runs beside
   it from the same source, with its own tow point, for comparison.
3. Simulated with Drake's Simulator, logged with ``LogVectorOutput``; writes plots of roll
   and tow point motion, a Meshcat animation (``animation.html``) and ``summary.json``.

Usage::

    python diagrams/identified_roll_tow_point.py [--duration 300] [--output-dir DIR]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from tow_drake import sysid
from tow_drake.io.results import atomic_output_dir
from tow_drake.sea.ship_in_waves import SAMPLE_PERIOD, sample_roll_record
from tow_drake.sea.ship_roll import ShipParams, ShipRoll, roll_coefficients
from tow_drake.sea.ship_wave_loads import WaveLoads, WaveLoadSource
from tow_drake.sea.tow_point import TowPoint, hold_reconstruction_filter
from tow_drake.sea.waves import IrregularSeaParams, JonswapParams, WaveField
from tow_drake.viz.animation import MeshcatRecorder
from tow_drake.viz.plots import save_figure

LOG_PERIOD = 0.1  # s, logging of the continuous signals
SEA = JonswapParams(significant_height=3.0, peak_period=12.0)  # a moderate beam sea


def identify(duration: float, order: int, seed: int) -> sysid.StateSpaceModel:
    """Simulate roll under JONSWAP with Drake, add noise, identify by ssest."""
    field = WaveField.irregular(IrregularSeaParams(spectrum=SEA, seed=seed))
    record = sample_roll_record("JONSWAP", field, duration, np.random.default_rng(seed))
    return sysid.ssest(record.u, record.y, order, SAMPLE_PERIOD)


def build_diagram(model: sysid.StateSpaceModel, seed: int, tow_point_arm, roll_axis_point):
    """Waves -> identified discrete roll -> filter -> tow point; true roll beside it."""
    builder = DiagramBuilder()
    field = WaveField.irregular(IrregularSeaParams(spectrum=SEA, seed=seed))
    source = builder.AddSystem(WaveLoadSource(WaveLoads(field)))
    source.set_name("waves")
    identified = builder.AddSystem(model.to_drake())
    identified.set_name("identified_roll")
    smoother = builder.AddSystem(hold_reconstruction_filter(model.dt))
    smoother.set_name("hold_reconstruction")
    tow_point = builder.AddSystem(TowPoint(tow_point_arm, roll_axis_point))
    tow_point.set_name("tow_point")
    true_roll = builder.AddSystem(ShipRoll())
    true_roll.set_name("true_roll")
    true_tow_point = builder.AddSystem(TowPoint(tow_point_arm, roll_axis_point))
    true_tow_point.set_name("true_tow_point")

    builder.Connect(source.GetOutputPort("roll_moment"), identified.GetInputPort("u0"))
    builder.Connect(identified.GetOutputPort("y0"), smoother.GetInputPort("u0"))
    builder.Connect(smoother.GetOutputPort("y0"), tow_point.GetInputPort("roll_state"))
    builder.Connect(source.GetOutputPort("roll_moment"), true_roll.GetInputPort("roll_moment"))
    builder.Connect(true_roll.GetOutputPort("state"), true_tow_point.GetInputPort("roll_state"))
    logs = {
        "moment": LogVectorOutput(source.GetOutputPort("roll_moment"), builder, LOG_PERIOD),
        "moment_sampled": LogVectorOutput(
            source.GetOutputPort("roll_moment"), builder, SAMPLE_PERIOD
        ),
        "true_roll_sampled": LogVectorOutput(
            true_roll.GetOutputPort("roll_angle"), builder, SAMPLE_PERIOD
        ),
        "identified_sampled": LogVectorOutput(
            identified.GetOutputPort("y0"), builder, SAMPLE_PERIOD
        ),
        "identified_smooth": LogVectorOutput(smoother.GetOutputPort("y0"), builder, LOG_PERIOD),
        "tow_point": LogVectorOutput(tow_point.GetOutputPort("kinematics"), builder, LOG_PERIOD),
        "true_roll": LogVectorOutput(true_roll.GetOutputPort("state"), builder, LOG_PERIOD),
        "true_tow_point": LogVectorOutput(
            true_tow_point.GetOutputPort("kinematics"), builder, LOG_PERIOD
        ),
    }
    return builder.Build(), logs


def plot_roll(data: dict, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(
        data["t"],
        np.degrees(data["true_roll"][0]),
        "k-",
        lw=2,
        alpha=0.4,
        label="true continuous roll model",
    )
    ax.step(
        data["t_sampled"],
        np.degrees(data["identified_sampled"][0]),
        where="pre",  # Drake's output y[k] holds on (t_k-1, t_k]
        label="identified discrete model (held samples)",
    )
    ax.plot(data["t"], np.degrees(data["identified_smooth"][0]), label="reconstructed (filter)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("roll (deg)")
    ax.set_title("Roll: identified discrete LTI model in a Drake Diagram vs the true model")
    ax.legend(fontsize=8)
    save_figure(fig, path, dpi=120)


def plot_tow_point(data: dict, path: Path) -> None:
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    labels = ["east y (m)", "down z (m)"]
    for column, index in enumerate((1, 2)):
        axes[0, column].plot(
            data["t"], data["true_tow_point"][index], "k-", lw=2, alpha=0.4, label="true"
        )
        axes[0, column].plot(data["t"], data["tow_point"][index], label="identified")
        axes[0, column].set_ylabel(f"position {labels[column]}")
        axes[1, column].plot(data["t"], data["true_tow_point"][3 + index], "k-", lw=2, alpha=0.4)
        axes[1, column].plot(data["t"], data["tow_point"][3 + index])
        axes[1, column].set_ylabel(f"velocity {labels[column].split()[0]} (m/s)")
        axes[1, column].set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Tow point on the lever arm (world NED)")
    save_figure(fig, path, dpi=120)


def write_animation(data: dict, ship: ShipParams, arm, axis_point, path: Path) -> None:
    """Meshcat: a box hull rolling with the identified model, the tow point and its arm."""
    recorder = MeshcatRecorder(frames_per_second=10.0)
    recorder.add_water_surface(size=400.0)
    hull_height = 20.0  # m, display only
    recorder.add_box("hull", (ship.length, ship.breadth, hull_height))
    recorder.add_sphere("tow_point", 3.0)
    recorder.add_box("lever_arm", (1.0, 1.0, float(np.hypot(arm[1], arm[2]))))
    recorder.look_at(axis_point, 350.0)
    recorder.start()
    axis_point = np.asarray(axis_point, dtype=float)
    keel_offset = np.array([0.0, 0.0, 0.5 * hull_height - 3.0])  # box centre below G
    stride = max(1, round(0.2 / LOG_PERIOD))
    for k in range(0, data["t"].size, stride):
        phi = data["identified_smooth"][0, k]
        c, s = np.cos(phi), np.sin(phi)
        R_WB = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        time_k = float(data["t"][k])
        recorder.set_pose("hull", time_k, axis_point + R_WB @ keel_offset, R_WB)
        p_WT = data["tow_point"][:3, k]
        recorder.set_pose("tow_point", time_k, p_WT)
        arm_middle = axis_point + R_WB @ (np.array([arm[0], 0.5 * arm[1], 0.5 * arm[2]]))
        recorder.set_pose("lever_arm", time_k, arm_middle, R_WB)
    recorder.save(path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=300.0, help="diagram run (s)")
    parser.add_argument(
        "--identification-duration",
        type=float,
        default=1800.0,
        help="length of the identification record (s)",
    )
    parser.add_argument("--order", type=int, default=2, help="identified model order")
    parser.add_argument(
        "--lever-height", type=float, default=15.0, help="tow point height above the roll axis (m)"
    )
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--no-animation", action="store_true")
    parser.add_argument("--output-dir", type=Path, default=Path("output/identified_roll_tow_point"))
    args = parser.parse_args(argv)
    ship = ShipParams()
    arm = (-0.5 * ship.length, 0.0, -args.lever_height)
    axis_point = (0.0, 0.0, -3.0)  # m, near G: KG 12.33 m at 9.32 m draft

    started = time.perf_counter()
    model = identify(args.identification_duration, args.order, args.seed)
    period, damping = model.dominant_mode()
    diagram, logs = build_diagram(model, args.seed + 100, arm, axis_point)
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-6)
    simulator.AdvanceTo(args.duration)
    context = simulator.get_context()
    data = {name: log.FindLog(context).data() for name, log in logs.items()}
    data["t"] = logs["moment"].FindLog(context).sample_times()
    data["t_sampled"] = logs["identified_sampled"].FindLog(context).sample_times()

    # 1. the discrete LinearSystem in the Diagram vs the model's own simulation, at t_k
    sampled_moment = data["moment_sampled"][0]
    own_simulation = model.simulate(sampled_moment)
    drake_error = float(np.max(np.abs(data["identified_sampled"][0] - own_simulation)))
    # 2. identified vs true roll at the sample instants, and the filter's lag
    settled_k = data["t_sampled"] >= min(60.0, 0.5 * args.duration)  # both start at rest
    true_sampled = data["true_roll_sampled"][0, settled_k]
    sample_error = data["identified_sampled"][0, settled_k] - true_sampled
    settled = data["t"] >= min(60.0, 0.5 * args.duration)
    true_roll = data["true_roll"][0, settled]
    roll_error = data["identified_smooth"][0, settled] - true_roll
    shifts = np.arange(-10, 11)  # log periods; negative: the identified output leads
    smooth = data["identified_smooth"][0, settled]
    lag_errors = [
        np.sqrt(np.mean((smooth[k:] - true_roll[: true_roll.size - k]) ** 2))
        if k >= 0
        else np.sqrt(np.mean((smooth[:k] - true_roll[-k:]) ** 2))
        for k in shifts
    ]
    filter_lag = float(shifts[int(np.argmin(lag_errors))] * LOG_PERIOD)
    radius = np.hypot(data["tow_point"][1] - axis_point[1], data["tow_point"][2] - axis_point[2])
    summary = {
        "identified_order": model.order,
        "identified_period_s": period,
        "identified_damping_ratio": damping,
        "true_period_s": roll_coefficients().natural_period,
        "true_damping_ratio": roll_coefficients().damping_ratio,
        "drake_vs_model_simulation_max_error_rad": drake_error,
        "roll_rms_true_deg": float(np.degrees(np.sqrt(np.mean(true_roll**2)))),
        "roll_rms_error_at_samples_deg": float(np.degrees(np.sqrt(np.mean(sample_error**2)))),
        "roll_rms_error_filtered_deg": float(np.degrees(np.sqrt(np.mean(roll_error**2)))),
        "filter_lag_s": filter_lag,
        # the filter's group delay 2 zeta / omega_f; the discrete output, which uses x[k+1]
        # on (t_k, t_k+1], leads the sampled truth by up to one sample and offsets it
        "filter_group_delay_s": float(2.0 * 2**-0.5 / (np.pi / SAMPLE_PERIOD)),
        "tow_point_lever_radius_m": [float(radius.min()), float(radius.max())],
        "tow_point_max_lateral_speed_m_s": float(np.max(np.abs(data["tow_point"][4]))),
        "wall_time_s": time.perf_counter() - started,
        "diagram_systems": [system.get_name() for system in diagram.GetSystems()],
    }
    with atomic_output_dir(args.output_dir) as folder:
        plot_roll(data, folder / "roll.png")
        plot_tow_point(data, folder / "tow_point.png")
        np.savez_compressed(
            folder / "logs.npz",
            **{k: v for k, v in data.items()},
        )
        if not args.no_animation:
            write_animation(data, ship, arm, axis_point, folder / "animation.html")
        (folder / "summary.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps(summary, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
