"""Output files: the one place where atstar names and writes them.

Every writer (pictures, GIFs, logs, metrics, maps, sweep summaries) writes to a
temporary name in the target's folder and renames it onto the target when it
is complete ([`replacing()`][replacing]), so that Ctrl-C or an error part-way leaves the
previous file, or none, never a truncated one. File names made from scene ids
(``biwi_hotel:5``) go through [`safe_file_name()`][safe_file_name], so that they are valid on
Windows and survive scp.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
from collections.abc import Iterator
from typing import IO, Any, Union

__all__ = ["open_replacing", "replacing", "safe_file_name"]

PathLike = Union[str, "os.PathLike[str]"]

#: Characters kept in file names: letters, digits, '.', '_' and '-' (portable file names, POSIX).
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]")


def safe_file_name(name: str) -> str:
    """``name`` with every character other than letters, digits, ``.``, ``_`` and ``-`` replaced by
    ``_`` (``:`` ``/`` ``\\`` spaces ``*`` ``?`` ...), and no leading dot (no hidden file):
    ``"trajectory_biwi_hotel:5_atstar.png"`` -> ``"trajectory_biwi_hotel_5_atstar.png"``."""
    safe = _UNSAFE.sub("_", str(name))
    if safe.startswith("."):
        safe = "_" + safe[1:]
    return safe or "_"


@contextlib.contextmanager
def replacing(path: PathLike) -> Iterator[str]:
    """A temporary file name to write instead of ``path``; renamed onto ``path`` when the block ends.

    The name is in the same folder (so the rename is atomic) and ends with the
    same extension (so matplotlib, Pillow and numpy pick the format from it),
    e.g. ``.metrics.3fa9c2d1.part.json`` for ``metrics.json``. If the block
    raises (an error, ``KeyboardInterrupt``), the temporary file is removed and
    ``path`` is left as it was.
    """
    target = os.fspath(path)
    folder, name = os.path.split(os.path.abspath(target))
    stem, ext = os.path.splitext(name)
    part = os.path.join(folder, f".{stem}.{secrets.token_hex(4)}.part{ext}")
    try:
        yield part
        os.replace(part, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(part)
        raise


@contextlib.contextmanager
def open_replacing(path: PathLike, mode: str = "w", **kwargs: Any) -> Iterator[IO[Any]]:
    """``open(path, mode, **kwargs)`` through [`replacing()`][replacing]: the file appears when it is closed, whole."""
    with replacing(path) as part, open(part, mode, **kwargs) as fh:
        yield fh
