"""
Gaits: the serpenoid the gait driver plays, an ellipse in shape space, Fourier-series gaits.

Serpenoid: joint k (0-based) follows alpha_k(t) = c_k + A sin(omega t + k phi),
omega = 2 pi f, c_k a constant offset (0 by default; a loop off the straight shape, as a
floating chain needs to turn or a kinematic snake to keep off its singular shapes), with
the analytical rate
alpha_dot_k(t) = A omega cos(omega t + k phi); t is seconds since the gait
started.  Ellipse (:class:`Ellipse`): the first two shape variables trace an
ellipse about a centre, r(t) = c + R(tilt) (a cos omega t, b sin omega t), the
others stay at the centre; counter-clockwise in (r_1, r_2).  Pure Python/numpy (no rclpy), like
:mod:`planar_kinematics.pipeline.config.parameters`: every check raises a
:class:`~planar_kinematics.locomotion.errors.GaitError` (a ``ValueError``) whose
message starts with the parameter's name.

Fourier gait (:class:`FourierGait`, the optimiser's output, read from a gait file):
r_j(phi) = mean_j + sum_k (cos_jk cos k phi + sin_jk sin k phi), k = 1..K, with
phi = 2 pi t / period.  Its YAML file holds ``joint_names``, ``period`` (s), ``mean``
(one value per joint), ``cos`` and ``sin`` (one list of K coefficients per joint),
and, as the optimiser writes it, ``objective``, ``direction``, ``displacement``
(x, y, theta per cycle, in beta at the start of the cycle), ``cost``, ``efficiency``
and ``params`` (the params file it was optimised for).
"""

from dataclasses import dataclass
import math
import numbers
from typing import Protocol

import numpy as np
from planar_kinematics.locomotion.errors import GaitError
import yaml


class Gait(Protocol):
    """
    A gait: the joints' path r(t) and rate r_dot(t), t seconds after its start.

    :class:`Serpenoid`, :class:`Ellipse` and :class:`FourierGait` are gaits; the
    driver, the swimming model and the optimiser take any of them.
    """

    frequency: float       # Hz: cycles per second

    def joints(self, t):
        """Return (r, r_dot) at times ``t`` (s), two arrays ``(..., n)``."""

    def describe(self):
        """Return a one-line summary."""


@dataclass(frozen=True)
class Serpenoid:
    """The serpenoid gait alpha_k(t) = c_k + A sin(omega t + k phi)."""

    joint_names: tuple
    amplitude: float
    frequency: float
    phase: float
    offset: tuple = ()      # c_k per joint, or () for none

    @property
    def omega(self):
        """Return the angular frequency omega = 2 pi f in rad/s."""
        return 2.0 * math.pi * self.frequency

    def joints(self, t):
        """
        Return (r, r_dot) at t seconds after the start: the serpenoid and its rate.

        :param t: time(s) in seconds, scalar or ``(...,)``
        :return: two arrays ``(..., n)``
        """
        t = np.asarray(t, dtype=float)[..., None]
        angle = self.omega * t + self.phase * np.arange(len(self.joint_names))
        r = self.amplitude * np.sin(angle)
        if self.offset:
            r = r + np.asarray(self.offset)
        return r, self.amplitude * self.omega * np.cos(angle)

    def describe(self):
        """Return a one-line summary."""
        offset = f', offset {list(self.offset)}' if self.offset else ''
        return (f'serpenoid gait on {list(self.joint_names)}: A = {self.amplitude:g}, '
                f'f = {self.frequency:g} Hz, phi = {self.phase:.4g} rad{offset}')


def number(values, name, minimum=None, strict=False, maximum=None):
    """
    Return ``values[name]`` as a finite float within its bounds.

    :param strict: whether ``minimum`` itself is refused
    :raises GaitError: naming ``name``
    """
    value = values.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GaitError(f'{name} = {value!r}: expected a number')
    value = float(value)
    if not math.isfinite(value):
        raise GaitError(f'{name} = {value}: must be finite')
    if minimum is not None and (value <= minimum if strict else value < minimum):
        bound = 'positive' if strict and minimum == 0.0 else f'>= {minimum:g}'
        raise GaitError(f'{name} = {value:g}: must be {bound}')
    if maximum is not None and value > maximum:
        raise GaitError(f'{name} = {value:g}: must be <= {maximum:g}')
    return value


def name_list(values, name):
    """
    Return ``values[name]`` as a tuple of distinct non-empty strings, or None if empty.

    :raises GaitError: naming ``name`` (and the index of a bad entry)
    """
    value = values.get(name)
    if value is None or (isinstance(value, (list, tuple)) and len(value) == 0):
        return None
    if isinstance(value, str) or not all(isinstance(v, str) for v in value):
        raise GaitError(f'{name} = {value!r}: expected a list of strings')
    for k, joint in enumerate(value):
        if not joint.strip():
            raise GaitError(f'{name}[{k}] is empty')
        if list(value).index(joint) != k:
            raise GaitError(f'{name}[{k}] = {joint!r} is a duplicate')
    return tuple(value)


def check_joint_names(gait, joint_names, whose='chain.joint_names'):
    """
    Refuse a gait that drives other joints than ``joint_names``, or in another order.

    :param whose: names ``joint_names`` in the message
    :raises GaitError: saying both lists
    """
    if list(gait.joint_names) != list(joint_names):
        raise GaitError(f'its joint_names {list(gait.joint_names)} are not {whose} '
                        f'{list(joint_names)}')


@dataclass(frozen=True)
class Ellipse:
    """An ellipse in the plane of the first two shape variables, traced at frequency f."""

    n: int
    axes: tuple            # (a, b): semi-axes, rad (or m)
    center: tuple          # n values
    tilt: float            # rad: the a axis's angle from r_1 towards r_2
    frequency: float

    @property
    def omega(self):
        """Return the angular frequency omega = 2 pi f in rad/s."""
        return 2.0 * math.pi * self.frequency

    def joints(self, t):
        """
        Return (r, r_dot) at t seconds: c + R(tilt) (a cos omega t, b sin omega t) and its rate.

        :param t: time(s) in seconds, scalar or ``(...,)``
        :return: two arrays ``(..., n)``
        """
        t = np.asarray(t, dtype=float)
        phase = self.omega * t
        a, b = self.axes
        c, s = math.cos(self.tilt), math.sin(self.tilt)
        x, y = a * np.cos(phase), b * np.sin(phase)
        x_dot, y_dot = -a * self.omega * np.sin(phase), b * self.omega * np.cos(phase)
        r = np.broadcast_to(np.asarray(self.center, dtype=float), t.shape + (self.n,)).copy()
        r_dot = np.zeros(t.shape + (self.n,))
        r[..., 0] += c * x - s * y
        r[..., 1] += s * x + c * y
        r_dot[..., 0] = c * x_dot - s * y_dot
        r_dot[..., 1] = s * x_dot + c * y_dot
        return r, r_dot

    def describe(self):
        """Return a one-line summary."""
        return (f'ellipse in shape space: semi-axes {self.axes[0]:g}, {self.axes[1]:g}, centre '
                f'{list(self.center)}, tilt {self.tilt:g} rad, f = {self.frequency:g} Hz')


def serpenoid(joint_names, amplitude=0.8, frequency=0.5, phase=math.pi / 2, offset=(0.0,)):
    """
    Return the :class:`Serpenoid` over joint_names, checked.

    :param offset: c_k, one value for every joint or one per joint
    :raises GaitError: naming the offending argument (the driver's parameter names)
    """
    joint_names = name_list({'joint_names': list(joint_names)}, 'joint_names')
    n = len(joint_names or ())
    offset = list(offset)
    if len(offset) not in (1, n):
        raise GaitError(f'offset has {len(offset)} values: give one for every joint or one '
                        f'per joint ({n})')
    offset = [number({'offset': v}, 'offset') for v in offset] * (n if len(offset) == 1 else 1)
    return Serpenoid(joint_names=joint_names, amplitude=number({'amplitude': amplitude},
                                                               'amplitude'),
                     frequency=number({'frequency': frequency}, 'frequency', 0.0, strict=True),
                     phase=number({'phase': phase}, 'phase'),
                     offset=tuple(offset) if any(offset) else ())


def ellipse(n, axes=(0.8, 0.8), center=None, tilt=0.0, frequency=0.5):
    """
    Return an :class:`Ellipse` gait for n >= 2 shape variables, checked.

    :raises GaitError: naming the offending option
    """
    if n < 2:
        raise GaitError(f'an ellipse gait needs at least two shape variables; the chain has {n}')
    values = {'axes': axes, 'tilt': tilt, 'frequency': frequency}
    if len(axes) != 2:
        raise GaitError(f'axes = {list(axes)}: expected two semi-axes')
    a, b = (number({'axes': v}, 'axes') for v in axes)
    center = [0.0] * n if center is None else list(center)
    if len(center) != n:
        raise GaitError(f'center has {len(center)} values, expected {n} (one per joint)')
    center = tuple(number({'center': v}, 'center') for v in center)
    return Ellipse(n=n, axes=(a, b), center=center, tilt=number(values, 'tilt'),
                   frequency=number(values, 'frequency', 0.0, strict=True))


@dataclass(frozen=True)
class FourierGait:
    """A closed gait r(phi) = mean + sum_k (cos_k cos k phi + sin_k sin k phi), phi = 2 pi t/T."""

    joint_names: tuple
    period: float
    mean: np.ndarray       # (n,)
    cos: np.ndarray        # (n, K)
    sin: np.ndarray        # (n, K)

    @property
    def frequency(self):
        """Return 1 / period in Hz."""
        return 1.0 / self.period

    @property
    def harmonics(self):
        """Return K, the number of harmonics per joint."""
        return self.cos.shape[1]

    def shape(self, phi):
        """
        Return (r, dr / dphi) at gait phases phi (rad), scalar or ``(...,)``.

        :return: two arrays ``(..., n)``
        """
        k = np.arange(1, self.harmonics + 1)
        angle = np.asarray(phi, dtype=float)[..., None] * k          # (..., K)
        c, s = np.cos(angle), np.sin(angle)
        r = self.mean + c @ self.cos.T + s @ self.sin.T
        r_prime = (s * -k) @ self.cos.T + (c * k) @ self.sin.T
        return r, r_prime

    def joints(self, t):
        """
        Return (r, r_dot) at t seconds after the start.

        :param t: time(s) in seconds, scalar or ``(...,)``
        :return: two arrays ``(..., n)``
        """
        omega = 2.0 * math.pi / self.period
        r, r_prime = self.shape(omega * np.asarray(t, dtype=float))
        return r, omega * r_prime

    def with_period(self, period):
        """Return the same loop traced in ``period`` seconds."""
        period = number({'period': period}, 'period', 0.0, strict=True)
        return FourierGait(self.joint_names, period, self.mean, self.cos, self.sin)

    def describe(self):
        """Return a one-line summary."""
        return (f'Fourier gait on {list(self.joint_names)}: {self.harmonics} harmonics, '
                f'period {self.period:g} s')


def _coefficients(document, name, n, path, K=None):
    rows = document.get(name)
    if not isinstance(rows, list) or len(rows) != n:
        raise GaitError(f'{path}: {name} = {rows!r}: expected {n} lists, one per joint')
    values = []
    for j, row in enumerate(rows):
        if not isinstance(row, list) or not row or not all(
                isinstance(v, numbers.Real) and not isinstance(v, bool) for v in row):
            raise GaitError(f'{path}: {name}[{j}] = {row!r}: expected a list of numbers')
        values.append([float(v) for v in row])
    lengths = {len(row) for row in values} | ({K} if K is not None else set())
    if len(lengths) != 1:
        raise GaitError(f'{path}: {name}: every joint needs the same number of harmonics '
                        f'(cos and sin alike); got {sorted(lengths)}')
    array = np.array(values)
    if not np.all(np.isfinite(array)):
        raise GaitError(f'{path}: {name} holds a non-finite value')
    return array


def fourier_gait_from_document(document, path='gait file'):
    """
    Validate a gait file's mapping and build the :class:`FourierGait`.

    :param path: named in error messages
    :raises GaitError: naming the file and the key
    """
    if not isinstance(document, dict):
        raise GaitError(f'{path}: expected a mapping with joint_names, period, mean, cos, sin')
    for key in ('joint_names', 'period', 'mean', 'cos', 'sin'):
        if key not in document:
            raise GaitError(f'{path}: {key} is missing')
    names = name_list(document, 'joint_names')
    if names is None:
        raise GaitError(f'{path}: joint_names is empty')
    n = len(names)
    try:
        period = number(document, 'period', 0.0, strict=True)
    except GaitError as error:
        raise GaitError(f'{path}: {error}') from None
    mean = document['mean']
    if not isinstance(mean, list) or len(mean) != n or not all(
            isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)
            for v in mean):
        raise GaitError(f'{path}: mean = {mean!r}: expected {n} finite numbers, one per joint')
    cos = _coefficients(document, 'cos', n, path)
    sin = _coefficients(document, 'sin', n, path, cos.shape[1])
    return FourierGait(names, period, np.array(mean, dtype=float), cos, sin)


def read_gait_file(path):
    """
    Read a gait file (YAML) into a :class:`FourierGait`.

    :raises GaitError: naming the file and what is wrong; OSError if it cannot be read
    """
    with open(path, encoding='utf-8') as stream:
        try:
            document = yaml.safe_load(stream)
        except UnicodeDecodeError as error:
            raise GaitError(f'{path}: not UTF-8 text ({error.reason})') from None
        except (yaml.YAMLError, ValueError) as error:
            # ValueError: a value PyYAML cannot build (a date 2020-13-45, !!float x).
            raise GaitError(f'{path}: not YAML: {error}') from None
    return fourier_gait_from_document(document, str(path))


def write_gait_file(path, gait, **results):
    """
    Write a :class:`FourierGait` as YAML, with the optimiser's results after the gait.

    :param results: objective, direction, displacement (3 values), cost, efficiency, params
    """
    document = {'joint_names': list(gait.joint_names), 'period': float(gait.period),
                'mean': [float(v) for v in gait.mean],
                'cos': [[float(v) for v in row] for row in gait.cos],
                'sin': [[float(v) for v in row] for row in gait.sin]}
    for key, value in results.items():
        document[key] = ([float(v) for v in value] if isinstance(value, (list, tuple, np.ndarray))
                         else (float(value) if isinstance(value, numbers.Real) else value))
    with open(path, 'w', encoding='utf-8') as stream:
        yaml.safe_dump(document, stream, sort_keys=False, default_flow_style=None)
