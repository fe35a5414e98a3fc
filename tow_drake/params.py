"""Parameter dataclasses with the source theses' data as documented defaults.

All quantities are SI. Every dataclass validates itself on construction and raises
:class:`ValueError` naming the field, its unit and the accepted range. Each can be loaded
from YAML with :func:`load_params`, which uses Drake's ``pydrake.common.yaml`` and rejects
unknown keys.

Sources
-------
Thesis Table 1 (towed system): cable density 1300 kg/m^3, length 200 m, Young's modulus
7e9 Pa, diameter 0.041 m; towing vehicle 8.2 m, 6950 kg, inertia (397.04, 3969.8, 3069.1)
kg m^2, centre of mass [0, 0, 0.2] m; towfish 3.3 m, 416 kg, inertia (28.64, 286.35,
301.47) kg m^2, centre of mass [1, 0, 0.12] m.
"""

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from pydrake.common.yaml import yaml_load_typed

from tow_drake._validation import (
    require_non_negative,
    require_positive,
    require_vector,
)

GRAVITY = 9.81  # standard gravity used throughout (m/s^2)
SEA_WATER_DENSITY = 1025.0  # (kg/m^3)


@dataclass
class WaterParams:
    """The water the system moves in.

    Attributes
    ----------
    density : float
        Water density (kg/m^3). Default: sea water, 1025.
    gravity : float
        Gravitational acceleration (m/s^2). Default 9.81.
    current : list of float, length 3
        Uniform current velocity in world NED (m/s). Default still water.
    """

    density: float = SEA_WATER_DENSITY
    gravity: float = GRAVITY
    current: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def __post_init__(self) -> None:
        self.density = require_non_negative("WaterParams.density", self.density, "kg/m^3")
        self.gravity = require_non_negative("WaterParams.gravity", self.gravity, "m/s^2")
        self.current = [
            float(c) for c in require_vector("WaterParams.current", self.current, 3, "m/s")
        ]

    @classmethod
    def air(cls) -> "WaterParams":
        """A medium of zero density: no buoyancy, drag or added mass (for in-air cases)."""
        return cls(density=0.0)


@dataclass
class CableParams:
    """A uniform tow cable.

    Attributes
    ----------
    length : float
        Unstretched length (m). Default 200.
    diameter : float
        Outer diameter, used for buoyancy, drag and added mass (m). Default 0.041.
    density : float
        Material (mean) density (kg/m^3). Default 1300.
    youngs_modulus : float
        Young's modulus E (Pa). Default 7e9; EA = 9.2418e6 N.
    bending_stiffness : float or None
        Bending stiffness EI (N m^2). ``None`` (default) means E pi d^4 / 64 = 970.97 N m^2;
        set it to study a cable whose bending stiffness is independent of E and d.
    normal_drag_coefficient : float
        Cn: normal drag per metre is 0.5 rho d Cn |v_n| v_n (-). Default 1.5.
    tangential_drag_coefficient : float
        Ct: tangential drag per metre is 0.5 rho pi d Ct |v_t| v_t, referred to the wetted
        perimeter as in WHOI Cable (-). Default 0.01.
    added_mass_coefficient : float
        Ca: normal added mass per metre is Ca rho pi d^2 / 4 (-). Default 1.0.
    axial_damping_ratio : float
        Internal (Kelvin-Voigt) damping of the axial strain rate, as a fraction of the
        critical damping of one element's axial mode (-). Default 0.0.
    bending_damping_ratio : float
        The same for the curvature rate (-). Default 0.0.
    """

    length: float = 200.0
    diameter: float = 0.041
    density: float = 1300.0
    youngs_modulus: float = 7.0e9
    bending_stiffness: float | None = None
    normal_drag_coefficient: float = 1.5
    tangential_drag_coefficient: float = 0.01
    added_mass_coefficient: float = 1.0
    axial_damping_ratio: float = 0.0
    bending_damping_ratio: float = 0.0

    def __post_init__(self) -> None:
        self.length = require_positive("CableParams.length", self.length, "m")
        self.diameter = require_positive("CableParams.diameter", self.diameter, "m")
        self.density = require_positive("CableParams.density", self.density, "kg/m^3")
        self.youngs_modulus = require_positive(
            "CableParams.youngs_modulus", self.youngs_modulus, "Pa"
        )
        if self.bending_stiffness is not None:
            self.bending_stiffness = require_non_negative(
                "CableParams.bending_stiffness", self.bending_stiffness, "N m^2"
            )
        for name in (
            "normal_drag_coefficient",
            "tangential_drag_coefficient",
            "added_mass_coefficient",
            "axial_damping_ratio",
            "bending_damping_ratio",
        ):
            setattr(self, name, require_non_negative(f"CableParams.{name}", getattr(self, name)))

    @property
    def area(self) -> float:
        """Cross-section area A = pi d^2 / 4 (m^2)."""
        return math.pi * self.diameter**2 / 4.0

    @property
    def axial_stiffness(self) -> float:
        """EA (N)."""
        return self.youngs_modulus * self.area

    @property
    def bending_stiffness_value(self) -> float:
        """EI (N m^2): ``bending_stiffness`` if set, else E pi d^4 / 64."""
        if self.bending_stiffness is not None:
            return self.bending_stiffness
        return self.youngs_modulus * math.pi * self.diameter**4 / 64.0

    @property
    def mass_per_length(self) -> float:
        """Structural mass per unit length rho_c A (kg/m)."""
        return self.density * self.area

    def wet_weight_per_length(self, water: WaterParams) -> float:
        """Weight less buoyancy per unit length, (rho_c - rho_w) g A (N/m)."""
        return (self.density - water.density) * water.gravity * self.area

    def added_mass_per_length(self, water: WaterParams) -> float:
        """Normal added mass per unit length, Ca rho_w pi d^2 / 4 (kg/m)."""
        return self.added_mass_coefficient * water.density * self.area


@dataclass
class VehicleParams:
    """A 6-DOF marine vehicle (rigid body) in Fossen's form.

    Attributes
    ----------
    length : float
        Overall length L (m); also the reference length of the hydrodynamic scaling.
    mass : float
        Mass m (kg).
    inertia : list of float, length 3
        Principal moments of inertia (Ixx, Iyy, Izz) about the centre of mass, in body axes
        (kg m^2). Must be positive and satisfy the triangle inequality.
    center_of_mass : list of float, length 3
        Centre of mass r_g in the body frame (forward, starboard, down) measured from the
        body origin (m).
    allow_inertia_triangle_violation : bool
        Accept principal moments that violate the triangle inequality (no rigid body has
        them). Default False. Only :meth:`towing_vehicle` sets it, to keep the thesis
        data verbatim: there Iyy = 3969.8 > Ixx + Izz = 3466.1 kg m^2.

    The defaults are the thesis towfish (Table 1).
    """

    length: float = 3.3
    mass: float = 416.0
    inertia: list[float] = field(default_factory=lambda: [28.64, 286.35, 301.47])
    center_of_mass: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.12])
    allow_inertia_triangle_violation: bool = False

    def __post_init__(self) -> None:
        self.length = require_positive("VehicleParams.length", self.length, "m")
        self.mass = require_positive("VehicleParams.mass", self.mass, "kg")
        inertia = require_vector("VehicleParams.inertia", self.inertia, 3, "kg m^2")
        for axis, value in zip(("Ixx", "Iyy", "Izz"), inertia, strict=True):
            require_positive(f"VehicleParams.inertia {axis}", value, "kg m^2")
        for i in range(3 if not self.allow_inertia_triangle_violation else 0):
            others = inertia.sum() - inertia[i]
            if inertia[i] > others * (1.0 + 1e-12):
                raise ValueError(
                    "VehicleParams.inertia must satisfy the triangle inequality "
                    f"(each moment <= sum of the other two), got {inertia.tolist()} kg m^2"
                )
        self.inertia = [float(v) for v in inertia]
        self.center_of_mass = [
            float(v)
            for v in require_vector("VehicleParams.center_of_mass", self.center_of_mass, 3, "m")
        ]

    @classmethod
    def towing_vehicle(cls) -> "VehicleParams":
        """The thesis's semi-submersible towing vehicle ("mother ship"), Table 1.

        The thesis inertia is kept verbatim although it is not that of a rigid body:
        Iyy = 3969.8 kg m^2 exceeds Ixx + Izz = 3466.1 kg m^2, and both Iyy and Izz look
        low for an 8.2 m hull (radius of gyration 0.09 L, where a slender hull has about
        0.25 L, as the towfish does). Pass your own ``inertia`` for a consistent body.
        """
        return cls(
            length=8.2,
            mass=6950.0,
            inertia=[397.04, 3969.8, 3069.1],
            center_of_mass=[0.0, 0.0, 0.2],
            allow_inertia_triangle_violation=True,
        )

    @classmethod
    def towfish(cls) -> "VehicleParams":
        """The thesis's towfish, Table 1."""
        return cls(
            length=3.3,
            mass=416.0,
            inertia=[28.64, 286.35, 301.47],
            center_of_mass=[1.0, 0.0, 0.12],
        )


ParamsT = TypeVar("ParamsT")


def load_params(
    schema: type[ParamsT],
    *,
    filename: str | Path | None = None,
    data: str | None = None,
    child_name: str | None = None,
    defaults: ParamsT | None = None,
) -> ParamsT:
    """Load a parameter dataclass from YAML and validate it.

    Parameters
    ----------
    schema : type
        The dataclass to load (for example :class:`CableParams`).
    filename, data : str, optional
        A YAML file, or YAML text; exactly one must be given.
    child_name : str, optional
        Load only this top-level key of the document.
    defaults : instance of ``schema``, optional
        Values for the keys the YAML leaves out (default: the dataclass defaults).

    Returns
    -------
    instance of ``schema``
        Validated by the dataclass's own checks.

    Raises
    ------
    ValueError
        On an unknown key, a badly typed value, or a value outside its accepted range.
    """
    if (filename is None) == (data is None):
        raise ValueError("load_params needs exactly one of filename= or data=")
    if defaults is None:
        defaults = schema()
    try:
        loaded = yaml_load_typed(
            schema=schema,
            filename=None if filename is None else str(filename),
            data=data,
            child_name=child_name,
            defaults=defaults,
        )
    except RuntimeError as error:
        source = filename if filename is not None else "YAML text"
        raise ValueError(f"cannot load {schema.__name__} from {source}: {error}") from error
    # Drake resolves field types at run time, so this module must not use
    # `from __future__ import annotations`. yaml_load_typed assigns fields after
    # construction: build anew so that the checks run.
    values: dict[str, Any] = {f.name: getattr(loaded, f.name) for f in dataclasses.fields(loaded)}
    return schema(**values)
