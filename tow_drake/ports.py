"""Port declarations that several systems share, on the layouts of :mod:`tow_drake.signals`."""

from pydrake.systems.framework import InputPort, LeafSystem

from tow_drake.signals import NUM_RIGID_STATES, AutopilotReference

REFERENCE_SIZE = len(AutopilotReference.get_fields())  # 3: depth, heading, speed


def declare_state_and_reference_inputs(system: LeafSystem) -> tuple[InputPort, InputPort]:
    """Declare the ``vehicle_state`` and ``reference`` vector inputs of a controller.

    Every controller of the scenarios' registry, and the LOS guidance that feeds one, reads
    a vehicle's state and an autopilot reference through these two ports, in this order.

    Parameters
    ----------
    system : LeafSystem
        The system being constructed (``LeafSystem_[T]`` of any scalar type T; the ports
        are then ``InputPort_[T]``).

    Returns
    -------
    vehicle_state : InputPort
        Size 12: [eta, nu] (:data:`~tow_drake.signals.VehicleState`), from a
        ``MarineVehicle``'s ``state`` output.
    reference : InputPort
        Size 3: [depth z_d (m), heading psi_d (rad), speed u_d (m/s)]
        (:data:`~tow_drake.signals.AutopilotReference`).
    """
    return (
        system.DeclareVectorInputPort("vehicle_state", NUM_RIGID_STATES),
        system.DeclareVectorInputPort("reference", REFERENCE_SIZE),
    )
