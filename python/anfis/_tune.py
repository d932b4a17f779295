"""``anfis.tune`` and ``anfis.ray_executor``: the closed-loop tuning of ``anfis tune``,
its flights flown in this process or by any executor — a ``concurrent.futures`` pool, or
a Ray cluster."""

from __future__ import annotations

import os
from typing import Any, Callable, Iterable, List, Optional, Union

from . import _anfis

__all__ = ["tune", "ray_executor"]

_Path = Union[str, "os.PathLike[str]"]


def _run_batch(item: Any) -> str:
    """Flies one batch ``(context, tasks, label)`` single-threaded and returns its costs
    (JSON). What every executor's workers run; a context that is a Ray object reference
    is fetched here, in the worker (its preparation is cached per process). A failure is
    re-raised naming the batch's tasks (``label``: candidates and flights)."""
    context, tasks, label = item
    try:
        if not isinstance(context, str):
            import ray

            context = ray.get(context)
        return _anfis._tune_batch(context, tasks, threads=1)
    except Exception as e:
        raise RuntimeError(f"{label}: {e}") from e


def tune(
    config: _Path,
    *,
    controller: str,
    models: _Path,
    out_dir: _Path,
    executor: Any = None,
    plant: Optional[_Path] = None,
    quiet: bool = False,
) -> dict:
    """Closed-loop tuning, as ``anfis tune --controller C --models M --config F
    --out-dir D`` runs it: the same files, byte for byte, and its ``--json`` summary
    returned as a dict.

    The search (CMA-ES, the rounds, the worst-flight additions) runs in this process;
    each generation's flights are self-contained tasks. ``executor=None`` flies them on
    every core of this process; any object with ``map(fn, iterable)`` returning results
    in order (``concurrent.futures.ThreadPoolExecutor`` or ``ProcessPoolExecutor``,
    ``anfis.ray_executor()``) flies them instead, in batches (the executor's ``batch``
    tasks each, or split evenly over its ``workers``), each batch single-threaded.
    Neither changes a bit of the result. ``plant`` is a plant file (JSON or TOML) in
    place of the thesis airframe. One line per generation goes to stderr unless
    ``quiet``.

    A failed batch raises ``RuntimeError`` naming its candidates and flights (the
    executor's exception as its cause); an interrupt raises ``KeyboardInterrupt``; in
    both cases nothing is written (the files are written together, at the end, each
    through a temporary file and a rename).
    """
    return _anfis._tune(
        os.fspath(config),
        controller=controller,
        models=os.fspath(models),
        out_dir=os.fspath(out_dir),
        plant=None if plant is None else os.fspath(plant),
        executor=executor,
        runner=_run_batch,
        batch=getattr(executor, "batch", None),
        workers=getattr(executor, "workers", None),
        quiet=quiet,
    )


class _RayExecutor:
    """Sends each item to a Ray task (one CPU, no retries), at most ``workers`` at once,
    and returns the results in order; ``put`` stores the run's context in Ray's object
    store once, so each worker fetches it instead of receiving it with every task."""

    def __init__(self, workers: Optional[int], batch: Optional[int]):
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise ValueError(f"workers: must be a positive int, got {workers!r}")
        if batch is not None and (not isinstance(batch, int) or batch < 1):
            raise ValueError(f"batch: must be a positive int, got {batch!r}")
        self._workers = workers
        self.batch = batch
        self._remote = None

    @staticmethod
    def _ray():
        try:
            import ray
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise RuntimeError(
                "anfis.ray_executor needs Ray: pip install ./python[ray]"
            ) from e
        if not ray.is_initialized():
            raise RuntimeError(
                "anfis.ray_executor: Ray is not initialized; call ray.init() first "
                '(ray.init(address="auto") to join a running cluster)'
            )
        return ray

    @property
    def workers(self) -> int:
        """Concurrent tasks at most: as given, else the cluster's CPUs."""
        if self._workers is not None:
            return self._workers
        return max(1, int(self._ray().cluster_resources().get("CPU", 1)))

    def put(self, obj: Any) -> Any:
        return self._ray().put(obj)

    def map(self, fn: Callable[[Any], Any], iterable: Iterable[Any]) -> List[Any]:
        ray = self._ray()
        if self._remote is None:
            self._remote = ray.remote(num_cpus=1, max_retries=0)(_call)
        items = list(iterable)
        limit = self.workers
        results: List[Any] = [None] * len(items)
        pending = {}
        nxt = 0
        while nxt < len(items) or pending:
            while nxt < len(items) and len(pending) < limit:
                pending[self._remote.remote(fn, items[nxt])] = nxt
                nxt += 1
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                k = pending.pop(ref)
                try:
                    results[k] = ray.get(ref)
                except Exception as e:
                    for other in pending:
                        ray.cancel(other)
                    # Ray's error carries the worker's traceback; its cause says what failed.
                    cause = getattr(e, "cause", None) or e
                    raise RuntimeError(f"Ray task {k + 1} of {len(items)}: {cause}") from e
        return results


def _call(fn: Callable[[Any], Any], item: Any) -> Any:
    return fn(item)


def ray_executor(workers: Optional[int] = None, batch: Optional[int] = None) -> _RayExecutor:
    """An executor for ``anfis.tune`` that flies batches as Ray tasks on the cluster
    ``ray.init`` connected to: at most ``workers`` tasks at once (default: the cluster's
    CPUs), each single-threaded, ``batch`` flights each (default: each generation split
    evenly over ``workers``, so per-task overhead stays small next to the flights). The
    run's airframe, configuration and models go to the object store once (``ray.put``).
    Raises ``RuntimeError`` when used before ``ray.init()``; a failed task fails the
    whole generation (no partial results). Needs ``pip install ./python[ray]``.
    """
    return _RayExecutor(workers, batch)
