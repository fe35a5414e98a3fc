"""Waves -> ship roll: the thesis's LNG carrier in its regular wave and in a JONSWAP sea.

Builds, for each sea, the Diagram

    WaveLoadSource --roll_moment--> ShipRoll (linear and nonlinear)

simulates it with Drake's Simulator, logs with LogVectorOutput, and writes to the output
directory (whole or not at all):

- ``regular_wave.png``, ``jonswap.png``: elevation (m), roll moment (N m) and roll angle
  (deg, both model variants) against time;
- ``summary.json``: the roll natural period, the response amplitudes
  and the analytic steady amplitude of the linear model in the regular wave;
- ``animation.html``: a Meshcat recording of a box hull rolling on the wave surface
  (self-contained; open it in a browser).

Run ``python diagrams/ship_roll_waves.py --duration 20`` for a short run.
"""

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from pydrake.geometry import Rgba
from pydrake.math import RotationMatrix
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from tow_drake.io.results import write_results
from tow_drake.sea.ship_in_waves import add_roll_in_waves
from tow_drake.sea.ship_roll import ShipParams, roll_coefficients, roll_frequency_response
from tow_drake.sea.ship_wave_loads import WaveLoads
from tow_drake.sea.waves import IrregularSeaParams, RegularWaveParams, WaveField
from tow_drake.simulation import run_with_progress
from tow_drake.viz.animation import MeshcatRecorder

LOG_PERIOD = 0.1  # s
HULL_DEPTH = 26.0  # moulded depth of the display hull (m); not a thesis value
HULL_RGBA = Rgba(0.75, 0.2, 0.15, 1.0)
WATER_RGBA = Rgba(0.1, 0.35, 0.7, 0.6)
NUM_WATER_STRIPS = 40
WATER_HALF_WIDTH = 300.0  # m, across the wave direction shown
WATER_LENGTH = 500.0  # m


def simulate_sea(wave_field: WaveField, ship: ShipParams, duration: float, label: str) -> dict:
    """Simulate wave -> roll for both model variants; return the logs as arrays."""
    builder = DiagramBuilder()
    source, rolls = add_roll_in_waves(
        builder, WaveLoads(wave_field, ship), variants=("linear", "nonlinear")
    )
    source.set_name("waves")
    loggers = {}
    for variant, roll in rolls.items():
        roll.set_name(f"roll_{variant}")
        loggers[variant] = LogVectorOutput(roll.GetOutputPort("roll_angle"), builder, LOG_PERIOD)
    elevation_logger = LogVectorOutput(source.GetOutputPort("elevation"), builder, LOG_PERIOD)
    moment_logger = LogVectorOutput(source.GetOutputPort("roll_moment"), builder, LOG_PERIOD)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    # fifth-order error-controlled Runge-Kutta: ~35x fewer steps than the default RK3 here
    ResetIntegratorFromFlags(simulator, "runge_kutta5", LOG_PERIOD)
    simulator.get_mutable_integrator().set_target_accuracy(1e-8)
    run_with_progress(simulator, duration, label=label)
    context = simulator.get_context()
    result = {
        "time": elevation_logger.FindLog(context).sample_times(),
        "elevation": elevation_logger.FindLog(context).data()[0],
        "roll_moment": moment_logger.FindLog(context).data()[0],
    }
    for variant, logger in loggers.items():
        result[f"roll_{variant}"] = logger.FindLog(context).data()[0]
    return result


def plot_sea(result: dict, title: str, path: Path) -> None:
    """Three stacked panels: elevation, roll moment, roll angle in degrees."""
    figure, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    time = result["time"]
    axes[0].plot(time, result["elevation"], color="tab:blue")
    axes[0].set_ylabel("elevation (m)")
    axes[1].plot(time, result["roll_moment"], color="tab:green")
    axes[1].set_ylabel("roll moment (N m)")
    axes[2].plot(time, np.degrees(result["roll_linear"]), label="linear")
    axes[2].plot(time, np.degrees(result["roll_nonlinear"]), "--", label="nonlinear")
    axes[2].set_ylabel("roll angle (deg)")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(loc="upper right")
    for axis in axes:
        axis.grid(True, alpha=0.3)
    axes[0].set_title(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def analytic_regular_amplitude(moment_amplitude: float, frequency: float, ship: ShipParams):
    """|phi| = M_a |C (i omega I - A)^-1 B| of the linear model (rad)."""
    return moment_amplitude * abs(roll_frequency_response(frequency, ship)[0])


def write_animation(
    wave_field: WaveField, result: dict, ship: ShipParams, duration: float, path: Path
) -> None:
    """Record a box hull rolling on wave-surface strips with Meshcat; write the HTML.

    Poses are given in NED (the recorder converts to Drake's z-up display). The hull box
    rolls about the centre of gravity G, KG - d above the calm waterline; the water is a
    row of thin strips across the wave direction, each at the local elevation.
    """
    recorder = MeshcatRecorder(frames_per_second=10.0)
    recorder.add_box("hull", (ship.length, ship.breadth, HULL_DEPTH), HULL_RGBA)
    strip_width = 2.0 * WATER_HALF_WIDTH / NUM_WATER_STRIPS
    strip_east = np.linspace(
        -WATER_HALF_WIDTH + strip_width / 2, WATER_HALF_WIDTH - strip_width / 2, NUM_WATER_STRIPS
    )
    for index in range(NUM_WATER_STRIPS):
        recorder.add_box(f"water/strip_{index}", (WATER_LENGTH, strip_width, 0.5), WATER_RGBA)
    frame_times = np.arange(0.0, duration, 0.1)
    roll = np.interp(frame_times, result["time"], result["roll_nonlinear"])
    p_WG = np.array([0.0, 0.0, -(ship.vertical_center_of_gravity - ship.draft)])  # NED (m)
    p_GBox_B = np.array([0.0, 0.0, ship.vertical_center_of_gravity - HULL_DEPTH / 2.0])
    # the ship is at rest heading north: body y (starboard) is east
    elevations = np.stack([wave_field.elevation(frame_times, 0.0, y) for y in strip_east], axis=1)
    recorder.start()
    for frame, time in enumerate(frame_times):
        R_WB = RotationMatrix.MakeXRotation(roll[frame]).matrix()
        recorder.set_pose("hull", time, p_WG + R_WB @ p_GBox_B, R_WB)
        for index, east in enumerate(strip_east):
            recorder.set_pose(
                f"water/strip_{index}", time, [0.0, east, 0.25 - elevations[frame, index]]
            )
    recorder.save(path)


def run(duration: float, output_dir: Path, seed: int, animate: bool = True) -> dict:
    """Simulate both seas, write the plots, summary and animation into ``output_dir``."""
    ship = ShipParams()
    coefficients = roll_coefficients(ship)
    regular_params = RegularWaveParams()
    regular_field = WaveField.regular(regular_params)
    jonswap_params = IrregularSeaParams(seed=seed)
    jonswap_field = WaveField.irregular(jonswap_params)
    regular = simulate_sea(regular_field, ship, duration, "regular wave")
    jonswap = simulate_sea(jonswap_field, ship, duration, "JONSWAP sea")

    moment_amplitude = float(np.max(np.abs(regular["roll_moment"])))
    frequency = regular_params.frequency()
    # steady amplitude over the last two wave periods (after the transient, if long enough)
    tail = regular["time"] >= max(0.0, duration - 2.0 * regular_params.period())
    summary = {
        "roll_natural_period_s": coefficients.natural_period,
        "added_roll_inertia_kg_m2": coefficients.added_inertia,
        "roll_damping_ratio": coefficients.damping_ratio,
        "regular_wave": {
            "frequency_rad_s": frequency,
            "roll_moment_amplitude_N_m": moment_amplitude,
            "analytic_steady_roll_amplitude_deg": math.degrees(
                analytic_regular_amplitude(moment_amplitude, frequency, ship)
            ),
            "simulated_roll_amplitude_last_two_periods_deg": {
                variant: math.degrees(float(np.max(np.abs(regular[f"roll_{variant}"][tail]))))
                for variant in ("linear", "nonlinear")
            },
        },
        "jonswap": {
            "significant_height_m": jonswap_params.spectrum.significant_height,
            "peak_period_s": jonswap_params.spectrum.peak_period,
            "peak_enhancement": jonswap_params.spectrum.peak_enhancement,
            "seed": seed,
            "elevation_std_m": float(np.std(jonswap["elevation"])),
            "roll_std_deg": {
                variant: math.degrees(float(np.std(jonswap[f"roll_{variant}"])))
                for variant in ("linear", "nonlinear")
            },
            "roll_max_deg": {
                variant: math.degrees(float(np.max(np.abs(jonswap[f"roll_{variant}"]))))
                for variant in ("linear", "nonlinear")
            },
        },
        "duration_s": duration,
    }

    jonswap_title = (
        f"JONSWAP Hs {jonswap_params.spectrum.significant_height} m, "
        f"Tp {jonswap_params.spectrum.peak_period} s, beam sea"
    )
    writers = {
        "regular_wave.png": lambda path: plot_sea(
            regular, "Regular wave, H 5.5 m, 288 m (thesis Table 1), beam sea", path
        ),
        "jonswap.png": lambda path: plot_sea(jonswap, jonswap_title, path),
        "animation.html": (
            lambda path: write_animation(regular_field, regular, ship, min(duration, 60.0), path)
        )
        if animate
        else None,
    }
    write_results(output_dir, writers, summary)
    return summary


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=600.0, help="simulated time (s)")
    parser.add_argument(
        "--output-dir", type=Path, default=Path("output/ship_roll_waves"), help="results"
    )
    parser.add_argument("--seed", type=int, default=0, help="JONSWAP phase seed")
    parser.add_argument("--no-animation", action="store_true", help="skip the Meshcat HTML")
    args = parser.parse_args(argv)
    if not args.duration > 0.0:
        parser.error(f"--duration must be positive (s), got {args.duration}")
    return run(args.duration, args.output_dir, args.seed, animate=not args.no_animation)


if __name__ == "__main__":
    main()
