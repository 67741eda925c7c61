"""The checkpoint folder of a distributed run: a manifest with the spec and its hash, and
one columnar file per finished tile, each written atomically.

Layout of ``DIR``::

    manifest.json                   format, analysis, the spec, its SHA-256, units
    tile-00000000-00000007.npz      columns of units 0..7 (numpy .npz: one array per
                                    column, exact float64), plus the spec hash and range

A file appears whole or not at all (written to a temporary name in the same folder,
flushed to disk, then renamed). A restarted run with the same spec reads the finished
tiles and computes only the rest, whatever its tile size; a run with a different spec is
refused with :class:`CheckpointError`, never mixed.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import tempfile
import warnings
import zipfile
from typing import Any, Dict, Iterator, List, Tuple

import numpy as np

from .. import ParamError

FORMAT = "wobble.distributed checkpoint 1"
MANIFEST = "manifest.json"
_TILE = re.compile(r"^tile-(\d{8})-(\d{8})\.npz$")


class CheckpointError(ParamError):
    """The checkpoint folder holds another run (a different spec) or files that do not
    belong to it; the message says what differs. A ``ParamError`` (a ``ValueError``)."""


def canonical(spec: Dict[str, Any]) -> str:
    """The spec as canonical JSON text: sorted keys, no spaces, floats in Python's
    shortest round-trip form (so the text, and its hash, identify the numbers exactly)."""
    return json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=False)


def spec_hash(spec: Dict[str, Any]) -> str:
    """SHA-256 of :func:`canonical`."""
    return hashlib.sha256(canonical(spec).encode()).hexdigest()


def _differences(a: Any, b: Any, path: str = "") -> Iterator[str]:
    """Where two specs differ, as dotted paths with both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            p = f"{path}.{k}" if path else str(k)
            if k not in a or k not in b:
                yield f"{p} ({'missing' if k not in a else a[k]!r} → {'missing' if k not in b else b[k]!r})"
            else:
                yield from _differences(a[k], b[k], p)
    elif a != b:
        yield f"{path or 'spec'} ({a!r} → {b!r})"


def _fsync_dir(path: str) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_atomic(path: str, write) -> None:
    """Write a file whole or not at all: ``write(fileobj)`` into a temporary file next to
    ``path``, flush and fsync it, rename it over ``path``, fsync the folder."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    _fsync_dir(folder)


class Checkpoint:
    """The checkpoint of one run in ``folder`` (created if missing).

    Opening it checks the manifest: a new folder gets one; an existing manifest must hold
    the same spec (else :class:`CheckpointError` naming the differences).
    """

    def __init__(self, folder: str, spec: Dict[str, Any], units: int, unit: str) -> None:
        self.folder = os.path.abspath(folder)
        self.spec = spec
        self.hash = spec_hash(spec)
        self.units = int(units)
        self.unit = unit
        if os.path.exists(self.folder) and not os.path.isdir(self.folder):
            raise CheckpointError(f"checkpoint = {folder!r}: exists and is not a folder")
        os.makedirs(self.folder, exist_ok=True)
        path = os.path.join(self.folder, MANIFEST)
        if os.path.exists(path):
            try:
                with open(path, encoding="utf-8") as f:
                    old = json.load(f)
            except (OSError, ValueError) as e:
                raise CheckpointError(
                    f"checkpoint = {folder!r}: cannot read {MANIFEST} ({e}); use another folder"
                ) from None
            if old.get("format") != FORMAT:
                raise CheckpointError(
                    f"checkpoint = {folder!r}: {MANIFEST} is not a wobble checkpoint "
                    f"(format {old.get('format')!r}, expected {FORMAT!r})"
                )
            if old.get("spec_hash") != self.hash:
                diff = list(_differences(old.get("spec"), spec))
                shown = "; ".join(diff[:6]) + (f"; … {len(diff) - 6} more" if len(diff) > 6 else "")
                raise CheckpointError(
                    f"checkpoint = {folder!r} holds a {old.get('analysis', '?')} run of a "
                    f"different spec (differs in: {shown or 'the hash'}); its tiles cannot be "
                    "mixed with this run: use a new folder, or delete this one to start over"
                )
        else:
            doc = {
                "format": FORMAT,
                "analysis": spec.get("analysis"),
                "spec_hash": self.hash,
                "units": self.units,
                "unit": unit,
                "spec": spec,
            }
            text = json.dumps(doc, indent=1, sort_keys=True, allow_nan=False) + "\n"
            write_atomic(path, lambda f: f.write(text.encode()))

    def _path(self, start: int, end: int) -> str:
        return os.path.join(self.folder, f"tile-{start:08d}-{end:08d}.npz")

    def finished(self) -> List[Tuple[int, int, Dict[str, np.ndarray]]]:
        """The finished tiles, as (start, end, columns), sorted and non-overlapping.

        A tile file of another spec is refused (:class:`CheckpointError`); an unreadable
        one (it cannot be half-written, so it was damaged afterwards) is skipped with a
        warning and computed again.
        """
        out = []
        for name in sorted(os.listdir(self.folder)):
            m = _TILE.match(name)
            if not m:
                continue
            start, end = int(m.group(1)), int(m.group(2))
            path = os.path.join(self.folder, name)
            try:
                with np.load(path, allow_pickle=False) as z:
                    cols = {k: z[k] for k in z.files}
            except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
                warnings.warn(f"checkpoint: {name} is unreadable ({e}); computing it again")
                continue
            h = str(cols.pop("__spec_hash__", ""))
            rng = cols.pop("__range__", None)
            if h != self.hash:
                raise CheckpointError(
                    f"checkpoint = {self.folder!r}: {name} belongs to another run (spec hash "
                    f"{h[:12] or 'missing'}…, this run {self.hash[:12]}…); use a new folder"
                )
            if rng is None or [int(v) for v in rng] != [start, end] or not 0 <= start < end <= self.units:
                raise CheckpointError(
                    f"checkpoint = {self.folder!r}: {name} does not hold {self.unit} {start}..{end} "
                    f"of 0..{self.units}; use a new folder"
                )
            out.append((start, end, cols))
        out.sort(key=lambda t: t[0])
        for (a0, b0, _), (a1, b1, _) in zip(out, out[1:]):
            if a1 < b0:
                raise CheckpointError(
                    f"checkpoint = {self.folder!r}: tiles {a0}..{b0} and {a1}..{b1} overlap; "
                    "use a new folder"
                )
        return out

    def write(self, start: int, end: int, cols: Dict[str, Any]) -> None:
        """Write one finished tile atomically."""
        arrays = {k: np.asarray(v) for k, v in cols.items()}
        arrays["__spec_hash__"] = np.array(self.hash)
        arrays["__range__"] = np.array([start, end], dtype=np.int64)
        write_atomic(self._path(start, end), lambda f: np.savez(f, **arrays))
