"""Generate the correction for an error pose nobody demonstrated.

* :class:`StrategyGenerator` learns, from the corrections of known error
  types, a regression of their RBF weights on the error pose (or other task
  parameters) and generates a timed pose trajectory for a new error pose,
  with its uncertainty;
* :class:`LocallyWeightedRegression` is one of its regressors;
* :func:`evaluate_leave_type_out` measures how well generators generalise,
  error type by error type, against baselines (:func:`default_generators`,
  among them :class:`PrototypeGenerator`), and
  :func:`summarize_leave_type_out` summarises it; :func:`check_insertion`
  is its geometric success check.

See :ref:`generation`.
"""

from ._evaluation import (
    PrototypeGenerator,
    check_insertion,
    default_generators,
    evaluate_leave_type_out,
    summarize_leave_type_out,
)
from ._generator import StrategyGenerator
from ._lwr import LocallyWeightedRegression

__all__ = [
    "LocallyWeightedRegression",
    "PrototypeGenerator",
    "StrategyGenerator",
    "check_insertion",
    "default_generators",
    "evaluate_leave_type_out",
    "summarize_leave_type_out",
]
