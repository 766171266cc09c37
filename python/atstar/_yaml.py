"""YAML as atstar reads it (scenario files, ROS map_server files): PyYAML's safe loader,
with numbers in exponent form read as numbers.

PyYAML follows YAML 1.1, where a float needs a dot (``1.0e-2``), so ``1e-2`` and
``5E+3`` come back as strings; YAML 1.2 and yaml-cpp (which ROS map_server
uses) read them as numbers, and so does this loader. Everything else is
``yaml.safe_load``'s.
"""

from __future__ import annotations

import re
from typing import IO, Any

import yaml

__all__ = ["YAMLError", "load"]

YAMLError = yaml.YAMLError


class _Loader(yaml.SafeLoader):
    """SafeLoader plus YAML 1.2's exponent floats (add_implicit_resolver copies the resolver
    table for this class: yaml.SafeLoader itself is left as it is)."""


_EXPONENT = re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")
_Loader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT, list("-+0123456789."))


def load(stream: str | bytes | IO[str] | IO[bytes]) -> Any:
    """The document in ``stream`` (text or a file), as ``yaml.safe_load`` gives it but with
    ``1e-2``-style numbers as floats. Raises ``yaml.YAMLError`` on a syntax error."""
    return yaml.load(stream, Loader=_Loader)  # a SafeLoader subclass: plain data only
