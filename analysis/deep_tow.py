"""Deep tow: which end bodies hold 200 m of the thesis cable's end at 120-210 m depth?

Steady straight tow of the thesis cable (``CableParams()``: 200 m, 0.041 m, Cn = 1.5,
Ct = 0.01) with a lumped body at its end B, in the frame of the tow point: end A pinned at
the origin, the water streaming past at the tow speed U (current ``[-U, 0, 0]``), the
body at rest in it (``AncfCable.solve_static``). The steady depth of end B is tabled for
tow speeds 0.5-4 m/s and body wet weights 200 N - 20 kN, for three bodies with the same
wet weight:

* ``clump``: a clump weight, body drag CdA = 0.2 m^2 only (the depressor without its
  wing);
* ``wing, lift off``: the depressor with its wing's drag but C_L = 0;
* ``depressor``: :meth:`TowedBodyParams.depressor` (1 m^2 wing, C_L = 1, C_Dw = 0.2):
  the wing's lift 0.5 rho C_L S U^2 pulls down.

Each body is steel (7850 kg/m^3; its mass only sets the wet weight here, the statics do
not depend on it). The depressor's numbers are illustrative (see
:meth:`TowedBodyParams.depressor`). A case whose static solve fails is reported as failed
in the table instead of stopping the run. The towfish's own depth is that of the cable's
end (a towfish hung below a depressor in a two-part tow is not modelled here).

Results go to ``<output-dir>/deep_tow.md`` (tables) and ``summary.json``. ``--quick``
runs a coarse grid on a coarser cable for a smoke test.
"""

import argparse
import dataclasses
import math
import sys
from collections.abc import Callable

import numpy as np

from tow_drake import AncfCable, CableParams, TowedBodyParams, WaterParams
from tow_drake.io.arguments import positive_int, study_parser
from tow_drake.io.markdown import markdown_table
from tow_drake.io.results import write_results

SPEEDS = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)  # (m/s)
WET_WEIGHTS = (200.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0)  # (N)
QUICK_SPEEDS = (0.5, 2.0, 4.0)
QUICK_WET_WEIGHTS = (200.0, 2000.0, 20000.0)
TARGET_DEPTH = (120.0, 210.0)  # (m) towfish depths sought
STEEL_DENSITY = 7850.0  # (kg/m^3)
ELEMENTS = 20  # 10 m elements
QUICK_ELEMENTS = 8
VARIANTS = ("clump", "wing, lift off", "depressor")


def end_body(variant: str, wet_weight: float, water: WaterParams) -> TowedBodyParams:
    """The end body of ``variant`` with wet weight ``wet_weight`` (N) in ``water``.

    A steel body, ``mass = W / (g (1 - rho_w / rho_steel))``, displaced volume
    ``mass / rho_steel``; the hydrodynamics of :meth:`TowedBodyParams.depressor`, its wing
    removed (``clump``), its lift off (``wing, lift off``) or as it is (``depressor``).
    """
    mass = wet_weight / (water.gravity * (1.0 - water.density / STEEL_DENSITY))
    body = TowedBodyParams.depressor(mass=mass, displaced_volume=mass / STEEL_DENSITY)
    if variant == "clump":
        return dataclasses.replace(
            body, wing_area=0.0, lift_coefficient=0.0, wing_drag_coefficient=0.0
        )
    if variant == "wing, lift off":
        return dataclasses.replace(body, lift_coefficient=0.0)
    if variant == "depressor":
        return body
    raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")


def steady_tow(body: TowedBodyParams, speed: float, elements: int) -> dict:
    """The steady tow of the thesis cable with ``body`` at end B, tow point at the origin.

    Returns
    -------
    dict
        ``end_depth_m``, ``layback_m`` (horizontal distance of the end behind the tow
        point), ``tow_tension_n`` (cable force on the tow point), ``tow_point_angle_deg``
        (the cable below the horizontal at the tow point), ``end_b_cable_angle_deg`` (the
        same at the body, from the solved cable's tangent), ``body_angle_deg`` (the same
        from the body's own force balance, :meth:`TowedBodyParams.steady_tow_angle`; they
        differ by up to about 8 degrees for the light, slow cases, where the cable's
        bending stiffness carries part of the end load as shear over a boundary layer
        ``sqrt(EI / T)`` of 1-2 m (with EI 10^4 times smaller they agree to 0.1 degree on
        80 elements)), ``iterations``; or ``error`` (the
        exception of a failed solve) with the solved values None.
    """
    water = WaterParams(current=[-speed, 0.0, 0.0])
    result = {
        "end_depth_m": None,
        "layback_m": None,
        "tow_tension_n": None,
        "tow_point_angle_deg": None,
        "body_angle_deg": math.degrees(body.steady_tow_angle(speed, WaterParams())),
        "end_b_cable_angle_deg": None,
        "iterations": None,
        "error": None,
    }
    try:
        cable = AncfCable(CableParams(), elements, water, end_b=body)
        context = cable.CreateDefaultContext()
        cable.GetInputPort("end_a_kinematics").FixValue(context, np.zeros(6))
        cable.GetInputPort("end_b_kinematics").FixValue(context, np.zeros(6))
        solution = cable.solve_static(context)
    except (ValueError, RuntimeError) as error:
        result["error"] = f"{type(error).__name__}: {error}"
        return result
    end = solution.q[6 * elements : 6 * elements + 3]
    end_tangent = solution.q[6 * elements + 3 : 6 * elements + 6]  # r' at end B, A to B
    on_tow_point = np.asarray(solution.end_a_force)  # the cable's pull on the tow point
    if not np.all(np.isfinite(solution.q)):
        result["error"] = "non-finite solution"
        return result
    result.update(
        end_depth_m=float(end[2]),
        layback_m=float(-end[0]),
        tow_tension_n=float(np.linalg.norm(on_tow_point)),
        tow_point_angle_deg=math.degrees(math.atan2(on_tow_point[2], -on_tow_point[0])),
        end_b_cable_angle_deg=math.degrees(math.atan2(end_tangent[2], -end_tangent[0])),
        iterations=int(solution.iterations),
    )
    return result


def reaches_target(depth: float | None) -> bool:
    """Whether a steady depth (m) lies in :data:`TARGET_DEPTH`."""
    return depth is not None and TARGET_DEPTH[0] <= depth <= TARGET_DEPTH[1]


def markdown(cases: list[dict], speeds, weights, elements: int) -> str:
    """The tables: one per variant, wet weight down, speed across, cell = end depth (m)."""
    lines = [
        "# Deep tow: steady depth of the cable's end (m)",
        "",
        f"Thesis cable, 200 m, {elements} elements, tow point pinned at the surface origin; "
        f"**bold**: within {TARGET_DEPTH[0]:.0f}-{TARGET_DEPTH[1]:.0f} m. "
        "`fail`: the static solve raised (see summary.json).",
        "",
    ]
    index = {(c["variant"], c["wet_weight_n"], c["speed_m_s"]): c for c in cases}
    header = ["wet weight (N)", *(f"{u:g} m/s" for u in speeds)]

    def table(variant: str, cell: Callable[[dict], str]) -> list[str]:
        """Wet weight down, speed across: ``cell`` of each case of ``variant``."""
        rows = [
            [f"{weight:g}", *(cell(index[(variant, weight, speed)]) for speed in speeds)]
            for weight in weights
        ]
        return markdown_table(header, rows)

    for variant in VARIANTS:
        lines += [f"## {variant}", "", *table(variant, depth_cell), ""]
    lines += ["## Tow-point tension (kN), depressor", "", *table("depressor", tension_cell), ""]
    return "\n".join(lines)


def depth_cell(case: dict) -> str:
    """The end depth of ``case`` (m), bold within :data:`TARGET_DEPTH`; ``fail`` if failed."""
    depth = case["end_depth_m"]
    if depth is None:
        return "fail"
    return f"**{depth:.1f}**" if reaches_target(depth) else f"{depth:.1f}"


def tension_cell(case: dict) -> str:
    """The tow-point tension of ``case`` (kN); ``fail`` if its solve failed."""
    tension = case["tow_tension_n"]
    return "fail" if tension is None else f"{tension / 1e3:.1f}"


def parse_arguments(argv: list[str] | None) -> argparse.Namespace:
    parser = study_parser(
        __doc__.split("\n\n")[0], output_dir="output/deep_tow", quick="coarse grid, 8 elements"
    )
    parser.add_argument(
        "--elements", type=positive_int, default=None, help="cable elements (default 20)"
    )
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_arguments(argv)
    speeds = QUICK_SPEEDS if args.quick else SPEEDS
    weights = QUICK_WET_WEIGHTS if args.quick else WET_WEIGHTS
    elements = args.elements or (QUICK_ELEMENTS if args.quick else ELEMENTS)
    water = WaterParams()
    cases = []
    for variant in VARIANTS:
        for weight in weights:
            body = end_body(variant, weight, water)
            for speed in speeds:
                case = {"variant": variant, "wet_weight_n": weight, "speed_m_s": speed}
                case.update(steady_tow(body, speed, elements))
                cases.append(case)
    # discretisation check: a mid-grid depressor case on twice the elements
    check_case = ("depressor", weights[len(weights) // 2], speeds[len(speeds) // 2])
    coarse = next(
        c for c in cases if (c["variant"], c["wet_weight_n"], c["speed_m_s"]) == check_case
    )
    fine = steady_tow(end_body(check_case[0], check_case[1], water), check_case[2], 2 * elements)
    in_target = [
        {k: c[k] for k in ("variant", "wet_weight_n", "speed_m_s", "end_depth_m")}
        for c in cases
        if reaches_target(c["end_depth_m"])
    ]
    failures = [
        {k: c[k] for k in ("variant", "wet_weight_n", "speed_m_s", "error")}
        for c in cases
        if c["error"] is not None
    ]
    angle_gaps = [
        abs(c["end_b_cable_angle_deg"] - c["body_angle_deg"])
        for c in cases
        if c["end_b_cable_angle_deg"] is not None
    ]
    summary = {
        "elements": elements,
        "target_depth_m": list(TARGET_DEPTH),
        "speeds_m_s": list(speeds),
        "wet_weights_n": list(weights),
        "cases": len(cases),
        "failed_cases": len(failures),
        "cases_in_target": len(in_target),
        "in_target": in_target,
        "failures": failures,
        "max_end_tangent_minus_body_angle_deg": max(angle_gaps, default=None),
        "discretisation_check": {
            "variant": check_case[0],
            "wet_weight_n": check_case[1],
            "speed_m_s": check_case[2],
            "end_depth_m": coarse["end_depth_m"],
            f"end_depth_{2 * elements}_elements_m": fine["end_depth_m"],
        },
        "results": cases,
    }
    table = markdown(cases, speeds, weights, elements)
    write_results(
        args.output_dir,
        {"deep_tow.md": lambda path: path.write_text(table + "\n", encoding="utf-8")},
        summary,
        stream=None,
    )
    sys.stdout.write(table + "\n")
    sys.stdout.write(
        f"{len(in_target)} of {len(cases)} cases within {TARGET_DEPTH[0]:.0f}-"
        f"{TARGET_DEPTH[1]:.0f} m, {len(failures)} failed; results in {args.output_dir}/\n"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
