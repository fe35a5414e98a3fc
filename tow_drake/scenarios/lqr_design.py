"""The towfish LQR of a scenario, designed on the scenario's own linearised towed system.

The controller registry's ``"lqr"`` (:func:`~tow_drake.scenarios.register_controller`,
done when this module is imported, as :mod:`tow_drake.scenarios` does): on the towfish an
:class:`~tow_drake.control.LqrController` whose gains :func:`towfish_lqr_gains` designs at
construction on :func:`lqr_plant`, the coupled linear model of the scenario's straight
steady tow (:func:`lqr_design_scenario`, linearised by
:func:`~tow_drake.scenarios.linear_tow.linearize_tow_system`); on the towing vehicle the
thesis's PD. The design needs the Diagram the controller will be part of, so it sits
above the Diagram's assembly and joins the registry from here.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import LeafSystem

from tow_drake.control import (
    AutopilotGains,
    LqrController,
    LqrDesign,
    TowfishLqrGains,
    design_towfish_lqr,
)
from tow_drake.control.lqr import remove_states
from tow_drake.linearization import LinearModel, PortEntry, Signal, linearize_diagram
from tow_drake.params import VehicleParams
from tow_drake.scenarios.controllers import build_controller, register_controller
from tow_drake.scenarios.linear_tow import linearize_tow_system, steady_tow_system
from tow_drake.scenarios.scenario import Scenario, Schedule

__all__ = ["lqr_design_scenario", "lqr_plant", "towfish_lqr_gains"]


def lqr_design_scenario(model: VehicleParams, scenario: Scenario) -> Scenario:
    """The scenario the towfish LQR is designed on: ``scenario``'s straight steady tow.

    The towfish is ``model`` (the controller's nominal parameters) and the plant is the
    model (``hydrodynamic_mismatch`` 0); the cable is continuous (``cable_time_step`` 0,
    ``runge_kutta3``: the linear model of the physical cable); the tow is straight (heading
    0, no LOS guidance: with no current the linear model does not depend on the heading)
    at ``tow_speed`` in still water and a calm sea (the current is a disturbance the
    integrals take up, the waves one the loop rejects; a ship's heave, roll and pitch are
    then zero, the towing vehicle needs no wave response);
    no depth change; the duration, logging and the placeholder's gains fixed (they do not
    enter the linear model). The towing vehicle keeps its controller but for ``"lqr"``
    (the PD there, see :data:`~tow_drake.scenarios.controllers.CONTROLLERS`) and ``"nn"``,
    replaced by the thesis's PD, its baseline: the adaptive controller's steady tow is no
    equilibrium of its own states (its speed channel drifts at the statics' trim), so it
    cannot be linearised there. The towfish's controller is a placeholder ``"pd"``, cut
    out of the linear model. Pursuit guidance as in ``scenario``.
    """
    towing = "pd" if scenario.towing_controller in ("lqr", "nn") else scenario.towing_controller
    return dataclasses.replace(
        scenario,
        towfish=model,
        hydrodynamic_mismatch=0.0,
        cable_time_step=0.0,
        integrator="runge_kutta3",
        heading=Schedule.constant(0.0),
        guidance=None,
        speed=None,
        towfish_depth_change=Schedule.constant(0.0),
        water=dataclasses.replace(scenario.water, current=[0.0, 0.0, 0.0], current_profile=None),
        sea=None,  # a calm sea: the waves, like the current, are disturbances
        wave_response="true",
        towing_controller=towing,
        towfish_controller="pd",
        # what the linear model does not depend on, fixed so that the design's cache
        # (towfish_lqr_gains) serves every scenario of the same steady tow
        duration=1.0,
        log_period=1.0,
        towfish_gains=AutopilotGains(),
        towfish_pd_gains=None,
        towfish_nn_gains=None,
    )


def lqr_plant(model: VehicleParams, scenario: Scenario) -> LinearModel:
    """The coupled linear model the towfish LQR is designed on.

    The Diagram of :func:`lqr_design_scenario` at its steady tow, linearised
    (:func:`~tow_drake.scenarios.linear_tow.linearize_tow_system`) with the towfish's loop broken
    at its rudder and elevator (inputs ``towfish_{rudder,elevator}_injected``, rad), the
    placeholder controller's states removed, the pursuit guidance's heading command as the
    output ``towfish_heading_command`` (rad; a zero row without pursuit) and the neutral
    modes removed (positions relative to the towing vehicle).
    """

    design = lqr_design_scenario(model, scenario)
    if design.towed_body != "towfish":
        raise ValueError("the LQR steers a towfish: Scenario.towed_body must be 'towfish'")
    _, system, context = steady_tow_system(design)
    points = ["towfish_rudder", "towfish_elevator"]
    plant = linearize_tow_system(
        system, context, inputs=[], outputs=["towfish_depth"], break_loop=points
    )
    fish = system.towfish
    if system.diagram.HasSubsystemNamed("towfish_guidance"):
        pursuit = system.diagram.GetSubsystemByName("towfish_guidance")
        entry = PortEntry(pursuit, "reference", 1, "output")
        breaks = [
            PortEntry(fish, "actuator_command", list(fish.actuator_names).index(name), "input")
            for name in ("rudder", "elevator")
        ]
        heading, _ = linearize_diagram(
            system.diagram,
            context,
            inputs=[],
            outputs=[Signal("towfish_heading_command", (entry,), "rad")],
            breaks=breaks,
        )
        if heading.state_names != plant.state_names:
            raise ValueError("the pursuit heading's linearisation has other states")
        row = heading.C
    else:
        row = np.zeros((1, plant.num_states))
    plant = dataclasses.replace(
        plant,
        C=np.vstack([plant.C, row]),
        D=np.vstack([plant.D, np.zeros((1, plant.num_inputs))]),
        output_names=[*plant.output_names, "towfish_heading_command"],
        output_units=[*plant.output_units, "rad"],
        y0=np.append(plant.y0, 0.0),
    )
    # the placeholder's commands (the broken loops' outputs) go with its states
    plant = remove_states(
        plant.select(outputs=["towfish_depth", "towfish_heading_command"]), "towfish_controller."
    )
    return plant.without_neutral_modes()


_LQR_CACHE: dict[str, TowfishLqrGains] = {}


def towfish_lqr_gains(model: VehicleParams, scenario: Scenario) -> TowfishLqrGains:
    """The towfish LQR of ``scenario`` for the towfish ``model`` (cached per design).

    :func:`~tow_drake.control.design_towfish_lqr` on :func:`lqr_plant` with the weights
    ``scenario.towfish_lqr`` (default :class:`~tow_drake.control.LqrDesign`). The cache's
    key is the design scenario and the weights (their repr): a scenario that differs only
    in what the design ignores (duration, schedules, mismatch, current) reuses it.
    """
    weights = scenario.towfish_lqr if scenario.towfish_lqr is not None else LqrDesign()
    key = repr((lqr_design_scenario(model, scenario), weights))
    if key not in _LQR_CACHE:
        gains = design_towfish_lqr(lqr_plant(model, scenario), weights)
        gains.tow_speed = scenario.tow_speed
        _LQR_CACHE[key] = gains
    return _LQR_CACHE[key]


def _lqr(model: VehicleParams, scenario: Scenario, role: str) -> LeafSystem:
    if role == "towing":  # the towing vehicle keeps the thesis's PD (see CONTROLLERS)
        return build_controller("pd", model, scenario, role)
    return LqrController(towfish_lqr_gains(model, scenario), model)


register_controller("lqr", _lqr)
