"""A YAML loader that reads numbers the way YAML 1.2 (and every user) does.

PyYAML follows YAML 1.1, whose float pattern needs a dot and a signed exponent, so ``200.0e9``,
``3.0e4`` and ``1e-6`` load as strings.  This loader adds the YAML 1.2 core-schema float pattern.
"""
from __future__ import annotations

import re

import yaml

_FLOAT_12 = re.compile(
    r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)


class Yaml12Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 floats (``2e11``, ``200.0e9``, ``1E-6``)."""


Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12, list("-+0123456789."))


def load(text: str):
    """Parse YAML text with :class:`Yaml12Loader`.

    Examples
    --------
    >>> load("E: 200.0e9\\nk: 3.0e4\\nn: 2")
    {'E': 200000000000.0, 'k': 30000.0, 'n': 2}
    """
    return yaml.load(text, Loader=Yaml12Loader)
