"""The tow cable by material (:class:`CableParams`) or as a line type (:class:`LineType`)."""

# Drake's yaml loader resolves dataclass field types at run time: no
# `from __future__ import annotations` in this module.

import math
from dataclasses import dataclass

from tow_drake._validation import (
    Validated,
    checked,
    finite,
    non_negative,
    positive,
)
from tow_drake.params.water import WaterParams


@dataclass
class CableParams(Validated):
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

    length: float = positive(200.0, "m")
    diameter: float = positive(0.041, "m")
    density: float = positive(1300.0, "kg/m^3")
    youngs_modulus: float = positive(7.0e9, "Pa")
    bending_stiffness: float | None = checked(None, "non_negative", "N m^2", optional=True)
    normal_drag_coefficient: float = non_negative(1.5)
    tangential_drag_coefficient: float = non_negative(0.01)
    added_mass_coefficient: float = non_negative(1.0)
    axial_damping_ratio: float = non_negative(0.0)
    bending_damping_ratio: float = non_negative(0.0)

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
class LineType(Validated):
    """A tow cable as line-type data (what a cable data sheet gives) rather than material.

    Attributes
    ----------
    length : float
        The line's unstretched length (m), as :attr:`CableParams.length`. Default 200.
    mass_per_length : float
        Mass in air per metre (kg/m). Default 1.716 (the thesis cable).
    wet_weight_per_length : float
        Weight in water per metre, (m - rho_w A_b) g (N/m); negative for a buoyant line.
        Default 3.56.
    axial_stiffness : float
        EA (N). Default 9.24e6.
    bending_stiffness : float
        EI (N m^2). Default 971.
    normal_drag_coefficient, tangential_drag_coefficient, added_mass_coefficient : float
        Cn, Ct, Ca on the hydrodynamic diameter (-), as in :class:`CableParams`. Defaults
        1.5, 0.01, 1.0.

    The hydrodynamic diameter is the one whose displaced volume gives the buoyancy,
    d = sqrt(4 A_b / pi) with A_b = (m g - w) / (rho_w g); density and Young's modulus
    follow as m / A_b and EA / A_b (:meth:`to_cable_params`).
    """

    length: float = positive(200.0, "m")
    mass_per_length: float = positive(1.716, "kg/m")
    wet_weight_per_length: float = finite(3.56, "N/m")
    axial_stiffness: float = positive(9.24e6, "N")
    bending_stiffness: float = non_negative(971.0, "N m^2")
    normal_drag_coefficient: float = non_negative(1.5)
    tangential_drag_coefficient: float = non_negative(0.01)
    added_mass_coefficient: float = non_negative(1.0)

    def to_cable_params(self, water: WaterParams) -> CableParams:
        """The same cable as :class:`CableParams` in ``water``.

        Raises
        ------
        ValueError
            If the line displaces no water (wet weight at least its weight in air) in a
            water of positive density.
        """
        weight = self.mass_per_length * water.gravity
        if water.density <= 0.0 or water.gravity <= 0.0:
            raise ValueError("LineType.to_cable_params needs water of positive density")
        displaced_area = (weight - self.wet_weight_per_length) / (water.density * water.gravity)
        if not displaced_area > 0.0:
            raise ValueError(
                "LineType.wet_weight_per_length must be below the weight in air "
                f"m g = {weight:.4g} N/m (the line must displace water), "
                f"got {self.wet_weight_per_length}"
            )
        return CableParams(
            length=self.length,
            diameter=math.sqrt(4.0 * displaced_area / math.pi),
            density=self.mass_per_length / displaced_area,
            youngs_modulus=self.axial_stiffness / displaced_area,
            bending_stiffness=self.bending_stiffness,
            normal_drag_coefficient=self.normal_drag_coefficient,
            tangential_drag_coefficient=self.tangential_drag_coefficient,
            added_mass_coefficient=self.added_mass_coefficient,
        )
