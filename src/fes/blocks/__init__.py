"""The generic blocks (sources, noise, math, nonlinear, dynamics, delay, lookup) and what a plugin's block may
use of their helpers: :class:`GenericBlock` (unit-agnostic ports) and the parameter checks :func:`scalar`,
:func:`real` and :func:`compact`, whose :class:`ParameterError` the assembly reports at the record's line
(``docs/blocks.md``)."""

from ._base import GenericBlock, ParameterError, compact, real, scalar

__all__ = ["GenericBlock", "ParameterError", "compact", "real", "scalar"]
