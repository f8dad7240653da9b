"""Where chunks run: in this process (default), local worker processes, or a Dask
distributed cluster. Each executor maps a function over (tag, argument) pairs and
yields (tag, result) as results complete, in any order.

Dask: tasks run with `retries`, and the scheduler reruns the tasks of a worker that
dies on the remaining workers, so a killed worker loses no point.

`running(pending)`: how many of `pending` unfinished tasks are on a worker now (each worker
thread runs one at a time; the progress display's count).

Workers started here run their compiled kernels on one thread each (NUMBA_NUM_THREADS=1):
N workers on N cores, not N x cores threads. Workers of a cluster given by address keep
their own setting (start them with NUMBA_NUM_THREADS equal to their threads' share).
"""

from __future__ import annotations

import multiprocessing
import os
import uuid
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Callable, Iterable, Iterator

from ..errors import InputError


ONE_THREAD = {"NUMBA_NUM_THREADS": "1"}


def _one_thread():
    """Initializer of a worker process (before numba is imported there)."""
    os.environ.update(ONE_THREAD)


class InProcess:
    name = "in-process"

    def imap(self, fn: Callable, items: Iterable) -> Iterator:
        for tag, arg in items:
            yield tag, fn(arg)

    def running(self, pending: int) -> int:
        return min(pending, 1)

    def map(self, fn: Callable, args: list) -> list:
        return ordered(self, fn, args)

    def close(self):
        pass


class Processes:
    """concurrent.futures process pool (spawned workers: no state shared with this process)."""

    name = "processes"

    def __init__(self, workers: int):
        if workers < 1:
            raise InputError(f"--processes: {workers}; allowed: 1 or more")
        self.workers = workers
        self.pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_one_thread)

    def imap(self, fn, items):
        futures = {self.pool.submit(fn, arg): tag for tag, arg in items}
        try:
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
        finally:
            for fut in futures:
                fut.cancel()

    def running(self, pending: int) -> int:
        return min(pending, self.workers)

    def map(self, fn, args):
        return ordered(self, fn, args)

    def close(self):
        self.pool.shutdown(cancel_futures=True)


class Dask:
    """A Dask distributed client: to `address` (tcp://HOST:PORT) or a LocalCluster."""

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None, retries: int = 3):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError("--dask/--scheduler: dask distributed is not installed; "
                             "install the optional extra: pip install 'flapfoil[distributed]'") from None
        self.retries = retries
        self.cluster = None
        if address is None:
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address=None, env=ONE_THREAD)
            address = self.cluster.scheduler_address
        try:
            self.client = Client(address, timeout="20s")
        except (OSError, TimeoutError) as err:
            raise InputError(f"--scheduler: cannot connect to {address} ({err})") from None

    def imap(self, fn, items):
        from distributed import as_completed as dask_completed

        run = uuid.uuid4().hex[:8]
        futures, tags = [], {}
        for tag, arg in items:
            fut = self.client.submit(fn, arg, key=f"flapfoil-{run}-{tag}", pure=False, retries=self.retries)
            futures.append(fut)
            tags[fut.key] = tag
        try:
            for fut in dask_completed(futures):
                yield tags[fut.key], fut.result()
                fut.release()
        finally:
            self.client.cancel(futures)

    def running(self, pending: int) -> int:
        """At most one task per thread of the workers connected now."""
        return min(pending, sum(self.client.nthreads().values()))

    def map(self, fn, args):
        return ordered(self, fn, args)

    def close(self):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def ordered(executor, fn, args: list) -> list:
    """Results of fn over args, in order, through any executor's imap."""
    out = [None] * len(args)
    for i, res in executor.imap(fn, enumerate(args)):
        out[i] = res
    return out


def make_executor(processes: int | None = None, dask: str | None = None, scheduler: str | None = None,
                  workers: int | None = None):
    """The executor the command-line options ask for (in-process when none)."""
    if sum(x is not None for x in (processes, dask, scheduler)) > 1:
        raise InputError("--processes, --dask and --scheduler: give at most one")
    if processes is not None:
        return Processes(processes)
    if dask is not None:
        if dask != "local":
            raise InputError(f"--dask: {dask!r}; allowed: local (or use --scheduler tcp://HOST:PORT)")
        return Dask(workers=workers)
    if scheduler is not None:
        return Dask(address=scheduler)
    return InProcess()
