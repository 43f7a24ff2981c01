"""Sweeps in chunks: on a Dask cluster (``busdyn.sweep(..., client=client)``) and into Parquet
partitions (``busdyn.sweep(..., out="dir/")``).

The grid is cut into contiguous chunks of cases in grid order. Each chunk runs through the
native sweep (``_core.sweep(..., cases=(start, stop))``, the GIL released, all the worker's
threads), which numbers its rows with the whole sweep's case numbers and computes every case
exactly as the local sweep does, so the chunks concatenated in order are bit-identical to the
local result. A failed chunk raises :class:`busdyn.SweepChunkError` naming its case range;
Ctrl-C (or any exception while waiting) cancels the chunks not yet finished.

A worker that dies mid-sweep (killed, out of memory) is Dask's business: the scheduler sends
its unfinished chunks to the other workers (``distributed.scheduler.allowed-failures``, 3 by
default, before a chunk counts as failed), so the sweep still completes and its rows are the
same.
"""

from __future__ import annotations

import math
import os
import pickle
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core
from ._errors import BusdynError

Columns = dict[str, NDArray[Any]]

#: Smallest default chunk, cases: about 0.1 s of work, so the ~1 ms a Dask task costs is noise.
MIN_CHUNK = 256
#: Largest default chunk, cases: about 40 MB of rows, and a lost worker loses little work.
MAX_CHUNK = 20_000
#: Default chunks per worker thread: enough for the scheduler to balance uneven workers.
CHUNKS_PER_THREAD = 4


class SweepChunkError(BusdynError):
    """A chunk of a chunked sweep failed. ``cases`` is its ``(start, stop)`` range of case
    numbers (grid order), ``cause`` the error the chunk raised (for an error in one case, a
    :class:`busdyn.SweepCaseError` naming that case's axis values)."""

    cases: tuple[int, int]
    cause: BaseException

    def __init__(self, cases: tuple[int, int], cause: BaseException) -> None:
        super().__init__(
            f"sweep chunk of cases {cases[0]}..{cases[1] - 1} failed: "
            f"{type(cause).__name__}: {cause}"
        )
        self.cases = cases
        self.cause = cause


SweepChunkError.__module__ = "busdyn"


def default_chunk_size(total: int, threads: int) -> int:
    """The chunk size for ``total`` cases on ``threads`` worker threads in all:
    ``total / (CHUNKS_PER_THREAD * threads)`` rounded up, kept within
    ``MIN_CHUNK..MAX_CHUNK`` (and never above ``total``).

    >>> default_chunk_size(100_000, 4)
    6250
    >>> default_chunk_size(25, 4)
    25
    """
    per = math.ceil(total / (CHUNKS_PER_THREAD * max(threads, 1)))
    return max(1, min(total, max(MIN_CHUNK, min(MAX_CHUNK, per))))


def chunks(total: int, size: int) -> list[tuple[int, int]]:
    """``(start, stop)`` ranges of at most ``size`` cases covering ``0..total`` in order.

    >>> chunks(10, 4)
    [(0, 4), (4, 8), (8, 10)]
    """
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise BusdynError(f"chunk_size {size!r}: a whole number of cases, 1 or more")
    return [(a, min(a + size, total)) for a in range(0, total, size)]


def run_chunk(args: tuple[Any, ...], replicates: int | None, cases: tuple[int, int]) -> Columns:
    """One chunk through the native sweep (what a Dask worker runs)."""
    # args is the native sweep's 7 positional arguments (busdyn.sweep builds them).
    native: Any = _core.sweep
    columns: Columns = native(*args, replicates=replicates, cases=cases)
    return columns


def concat(parts: list[Columns]) -> Columns:
    """Columns of consecutive chunks joined in order."""
    if not parts:
        return {}
    return {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}


def _picklable(what: str, value: Any) -> None:
    try:
        pickle.dumps(value)
    except Exception as e:  # noqa: BLE001 - any pickling failure means the same thing here
        raise BusdynError(
            f"{what} {value!r} cannot be sent to Dask workers ({e}); pass a dict of "
            "parameter overrides, or road=None (the default road)"
        ) from e


def _portable_args(args: tuple[Any, ...]) -> tuple[Any, ...]:
    """The native sweep's arguments with a Params object replaced by its dict (picklable)."""
    vary, params, road, *rest = args
    if isinstance(params, _core.Params):
        params = params.to_dict()
    _picklable("params", params)
    if road is not None:
        _picklable("road", road)
    return (vary, params, road, *rest)


def _worker_threads(client: Any) -> int:
    info = client.scheduler_info()
    return sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values()) or 1


def _dask_parts(
    client: Any,
    args: tuple[Any, ...],
    replicates: int | None,
    ranges: list[tuple[int, int]],
) -> Iterator[tuple[tuple[int, int], Columns]]:
    """Yield each chunk's columns in order as the cluster finishes them; cancel the rest on
    any exception (Ctrl-C included)."""
    args = _portable_args(args)
    # pure=False: a re-run sweep must run again, not reuse results the scheduler still holds.
    futures = [client.submit(run_chunk, args, replicates, r, pure=False) for r in ranges]
    try:
        for r, f in zip(ranges, futures, strict=True):
            try:
                part = f.result()
            except (KeyboardInterrupt, SystemExit):
                raise
            except Exception as e:
                raise SweepChunkError(r, e) from e
            f.release()
            yield r, part
    finally:
        client.cancel([f for f in futures if not f.done()])


def _local_parts(
    args: tuple[Any, ...], replicates: int | None, ranges: list[tuple[int, int]]
) -> Iterator[tuple[tuple[int, int], Columns]]:
    for r in ranges:
        try:
            yield r, run_chunk(args, replicates, r)
        except (KeyboardInterrupt, SystemExit):
            raise
        except BusdynError as e:
            raise SweepChunkError(r, e) from e


def _write_parquet(
    out: str | os.PathLike[str], parts: Iterator[tuple[tuple[int, int], Columns]]
) -> Path:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "out= writes Parquet through pyarrow: pip install 'busdyn[parquet]'"
        ) from e
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise BusdynError(f"out {str(folder)!r}: a folder for the Parquet partitions, not a file")
    folder.mkdir(parents=True, exist_ok=True)
    if any(folder.glob("part-*.parquet")):
        raise BusdynError(
            f"out {str(folder)!r}: an empty folder or a new one (it already holds part-*.parquet "
            "files, which the new rows would mix with)"
        )
    for i, ((start, _), cols) in enumerate(parts):
        table = pa.table({k: pa.array(v) for k, v in cols.items()})
        tmp = folder / f".part-{i:05d}.parquet.tmp"
        pq.write_table(table, tmp)
        # Named by chunk number (zero-padded), so reading the folder in name order is grid order.
        tmp.replace(folder / f"part-{i:05d}-case-{start:09d}.parquet")
    return folder


def chunked_sweep(
    args: tuple[Any, ...],
    replicates: int | None,
    total: int,
    client: Any | None,
    chunk_size: int | None,
    out: str | os.PathLike[str] | None,
) -> Columns | Path:
    """Run the sweep of ``args`` and ``replicates`` (the native sweep's) over ``total`` grid
    points in chunks, on ``client`` (a ``dask.distributed.Client``) or locally, returning the
    columns or, with ``out``, writing Parquet partitions into that folder and returning its
    path."""
    threads = _worker_threads(client) if client is not None else 1
    size = chunk_size if chunk_size is not None else default_chunk_size(total, threads)
    ranges = chunks(total, size)
    parts_of: Callable[[], Iterator[tuple[tuple[int, int], Columns]]]
    if client is not None:

        def parts_of() -> Iterator[tuple[tuple[int, int], Columns]]:
            return _dask_parts(client, args, replicates, ranges)

    else:

        def parts_of() -> Iterator[tuple[tuple[int, int], Columns]]:
            return _local_parts(args, replicates, ranges)

    if out is not None:
        return _write_parquet(out, parts_of())
    return concat([p for _, p in parts_of()])
