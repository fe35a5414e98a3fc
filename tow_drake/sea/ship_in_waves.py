"""A ship in waves as a Diagram piece: a wave-load source wired to a ship model.

:func:`add_roll_in_waves` adds a :class:`~tow_drake.sea.ship_wave_loads.WaveLoadSource` and one
:class:`~tow_drake.sea.ship_roll.ShipRoll` per model variant, each driven by the source's
``roll_moment``; :func:`add_heave_roll_pitch_in_waves` adds the source and a
:class:`~tow_drake.sea.ship_roll.ShipHeaveRollPitch` driven by its ``wave_loads``. Both
return the systems, so that a caller logs, samples or connects further what it needs.
:func:`sample_roll_record` builds the first in a Diagram of its own and samples it into an
identification :class:`~tow_drake.sysid.Record` (wave moment in, noisy roll angle out).

The roll records of the thesis's identification are sampled every :data:`SAMPLE_PERIOD`
(0.5 s) and carry white measurement noise of :data:`NOISE_FRACTION` (2 %) of the roll's
standard deviation; the scripts and tests that identify the roll model take both from here.
"""

from typing import NamedTuple

from pydrake.systems.framework import DiagramBuilder

from tow_drake.sea.ship_roll import ROLL_VARIANTS, ShipHeaveRollPitch, ShipRoll
from tow_drake.sea.ship_wave_loads import WaveLoads, WaveLoadSource
from tow_drake.sea.waves import WaveField
from tow_drake.sysid.records import Record, sample_record

__all__ = [
    "NOISE_FRACTION",
    "SAMPLE_PERIOD",
    "HeaveRollPitchInWaves",
    "RollInWaves",
    "add_heave_roll_pitch_in_waves",
    "add_roll_in_waves",
    "sample_roll_record",
]

SAMPLE_PERIOD = 0.5  # s, the thesis's sampling of the roll records
NOISE_FRACTION = 0.02  # measurement noise std / roll std of the identification records


class RollInWaves(NamedTuple):
    """The systems :func:`add_roll_in_waves` added: the source and the roll models."""

    source: WaveLoadSource
    rolls: dict[str, ShipRoll]

    @property
    def roll(self) -> ShipRoll:
        """The first (or only) roll model."""
        return next(iter(self.rolls.values()))


class HeaveRollPitchInWaves(NamedTuple):
    """The systems :func:`add_heave_roll_pitch_in_waves` added."""

    source: WaveLoadSource
    ship: ShipHeaveRollPitch


def add_roll_in_waves(
    builder, wave_loads: WaveLoads, *, variants: tuple[str, ...] = ("linear",)
) -> RollInWaves:
    """Add WaveLoadSource --roll_moment--> ShipRoll (one per variant) to ``builder``.

    Parameters
    ----------
    builder : pydrake.systems.framework.DiagramBuilder
    wave_loads : WaveLoads
        The wave field's loads on the ship, ``WaveLoads(wave_field, ship, water)``; the
        roll models are of the same ship in the same water.
    variants : tuple of str
        Roll model variants, each of ``"linear"``, ``"nonlinear"``; default linear only.

    Returns
    -------
    RollInWaves
        ``source`` and ``rolls`` (variant -> ShipRoll, in the order given).
    """
    unknown = [v for v in variants if v not in ROLL_VARIANTS]
    if unknown or not variants:
        raise ValueError(f"variants must be a non-empty tuple of {ROLL_VARIANTS}, got {variants!r}")
    source = builder.AddSystem(WaveLoadSource(wave_loads))
    rolls = {}
    for variant in variants:
        roll = builder.AddSystem(ShipRoll(wave_loads.ship, variant, wave_loads.water))
        builder.Connect(source.GetOutputPort("roll_moment"), roll.GetInputPort("roll_moment"))
        rolls[variant] = roll
    return RollInWaves(source, rolls)


def sample_roll_record(
    name: str, wave_field: WaveField, duration: float, rng, *, variant: str = "linear"
) -> Record:
    """Drake: wave moment -> roll model, sampled, with measurement noise on the roll.

    :func:`add_roll_in_waves` (the one ``variant``) in a Diagram of its own, simulated for
    ``duration`` (s) and sampled every :data:`SAMPLE_PERIOD` by
    :func:`~tow_drake.sysid.sample_record`: u is the wave roll moment (N m), y the roll
    angle (rad) with white noise of :data:`NOISE_FRACTION` of its standard deviation drawn
    from ``rng`` (a ``numpy.random.Generator``).
    """
    builder = DiagramBuilder()
    source, rolls = add_roll_in_waves(builder, WaveLoads(wave_field), variants=(variant,))
    return sample_record(
        name,
        builder,
        [source.GetOutputPort("roll_moment")],
        [rolls[variant].GetOutputPort("roll_angle")],
        duration,
        SAMPLE_PERIOD,
        rng=rng,
        noise_fraction=NOISE_FRACTION,
    )


def add_heave_roll_pitch_in_waves(builder, wave_loads: WaveLoads) -> HeaveRollPitchInWaves:
    """Add WaveLoadSource --wave_loads--> ShipHeaveRollPitch to ``builder``.

    ``wave_loads`` (``WaveLoads(wave_field, ship, water)``) drive a heave-roll-pitch model
    of the same ship in the same water.
    """
    source = builder.AddSystem(WaveLoadSource(wave_loads))
    model = builder.AddSystem(ShipHeaveRollPitch(wave_loads.ship, wave_loads.water))
    builder.Connect(source.GetOutputPort("wave_loads"), model.GetInputPort("wave_loads"))
    return HeaveRollPitchInWaves(source, model)
