"""FDD designs: the plugin API, the registry, state-space designs, residual evaluation and conformance.

>>> from fes.fdd import Design, Setting
>>> class Monitor(Design): ...   # see docs/designs.md

Public API (version :data:`API_VERSION`): :class:`Design`, :class:`ScalarDesign`, :class:`Setting`,
:class:`AlarmClass`, :class:`DesignContext`; the evaluation rules :class:`ThresholdConfirm`,
:class:`AdaptiveThreshold`, :class:`Cusum`, :class:`Latch`; :func:`load_design_class`,
:func:`register_design`, :func:`available_designs`; :func:`load_statespace`, :func:`save_statespace`;
:func:`check_design`. The blocks :class:`DesignBlock` (``fdd.design``) and :class:`StateSpaceDesignBlock`
(``fdd.statespace``) run designs in a simulation graph.
"""

from .._lazy import attach

__getattr__, __dir__, _exported = attach(__name__, {
    ".api": ["API_VERSION", "AlarmClass", "Design", "DesignBlock", "DesignContext", "DesignError", "DesignFailure",
             "ScalarDesign", "Setting"],
    ".bus": ["Bus", "BusSignal"],
    ".evaluation": ["AdaptiveThreshold", "Cusum", "Latch", "ThresholdConfirm"],
    ".registry": ["available_designs", "design_from_spec", "design_record", "load_design_class",
                  "register_design"],
    ".statespace": ["StateSpaceDesign", "StateSpaceDesignBlock", "StateSpaceFilter", "load_statespace",
                    "save_statespace"],
})
__all__ = [*_exported, "check_design"]


def check_design(*args, **kwargs):
    """Run the conformance suite on a design (see :func:`fes.fdd.conformance.check_design`)."""
    from .conformance import check_design as run

    return run(*args, **kwargs)
