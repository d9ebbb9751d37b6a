"""Where a study's runs execute: worker processes on this machine, or a Dask cluster."""

import dataclasses as dc
import os

from ppc_drake.scenario import ScenarioError
from ppc_drake.simulation.batch import BATCH_SIZE

RUNS_PER_WORKER = 25  # runs a worker process makes before it is replaced (memory, see map_tasks)
EXECUTORS = ("process", "dask")


@dc.dataclass(frozen=True)
class Executor:
    """How to run a study's tasks: kind "process" or "dask", workers (default: all cores), a
    Dask scheduler address (default: a local cluster), and the runs per batch of the batched
    engine (simulation/batch.py; None: its BATCH_SIZE; 1: every run alone)."""

    kind: str = "process"
    workers: int | None = None
    scheduler: str | None = None
    batch: int | None = None

    @property
    def batch_size(self):
        """The runs per batch the studies fly: batch, or the engine's BATCH_SIZE."""
        return self.batch or BATCH_SIZE


class WorkerDied(RuntimeError):
    """A worker process ended abruptly (a crash inside the simulation, or killed)."""

    def __init__(self, task):
        super().__init__(
            f"a worker process died while running {getattr(task, 'controller', '')} "
            f"task {getattr(task, 'index', '?')} (a crash in the simulation, or it was "
            "killed); the rows finished before it are kept"
        )


class CodeChanged(RuntimeError):
    """A worker imported other package sources than the study's process: the package was
    edited while the study ran (workers are spawned afresh and import it from disk), or a Dask
    worker runs another version."""


def _map_processes(tasks, on_result, function, workers, weight):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    # Fresh spawned workers every RUNS_PER_WORKER runs each: pydrake 1.51 never frees a
    # Diagram holding a Python system (drake #22515), so a long-lived worker would grow
    # with every run. (max_tasks_per_child would do this, but it deadlocks in Python 3.11.)
    workers = workers or os.cpu_count()
    for chunk in _chunks(tasks, workers * RUNS_PER_WORKER, weight):
        with ProcessPoolExecutor(
            max_workers=workers, mp_context=multiprocessing.get_context("spawn")
        ) as pool:
            futures = {pool.submit(function, t): t for t in chunk}
            for future in as_completed(futures):
                try:
                    row = future.result()
                except BrokenProcessPool:
                    raise WorkerDied(futures[future]) from None
                on_result(futures[future], row)


def _chunks(tasks, runs, weight):
    """The tasks in consecutive chunks of about `runs` runs each (a task is weight(task) runs)."""
    chunk, size = [], 0
    for task in tasks:
        chunk.append(task)
        size += weight(task)
        if size >= runs:
            yield chunk
            chunk, size = [], 0
    if chunk:
        yield chunk


def _map_dask(tasks, on_result, function, workers, scheduler):
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise ScenarioError(
            "--executor dask: dask.distributed is not installed (pip install 'ppc-drake[cluster]')"
        ) from None
    cluster = (
        None
        if scheduler
        else LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=True)
    )
    with Client(scheduler or cluster) as client:
        futures = {client.submit(function, t, pure=False): t for t in tasks}
        for future in as_completed(list(futures)):
            on_result(futures[future], future.result())
    if cluster is not None:
        cluster.close()


def map_tasks(tasks, on_result, function, *, executor=Executor(), weight=lambda task: 1):
    """Run function(task) for every task in parallel (function: a picklable module-level function
    of one task), calling on_result(task, row) in the parent as each finishes; weight(task) is
    how many runs a task holds (a worker process is replaced after RUNS_PER_WORKER runs).

    Results are a function of the task alone, so they do not depend on the executor, the number
    of workers or the order of completion.
    """
    if executor.kind == "process":
        _map_processes(tasks, on_result, function, executor.workers, weight)
    elif executor.kind == "dask":
        _map_dask(tasks, on_result, function, executor.workers, executor.scheduler)
    else:
        raise ScenarioError(f"--executor: unknown {executor.kind!r}; known: {', '.join(EXECUTORS)}")
