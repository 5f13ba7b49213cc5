"""The campaign engine: run independent simulation tasks on Dask, or serially in-process.

A campaign (``fdi-drake isolability``, ``fdi-drake montecarlo``) is a list of tasks, each a
tuple of plain data (scenario YAML text, seed, ...), and a module-level function that turns
one task into plain data (metrics, not logs). Drake's Python systems cannot be pickled, so
every task builds its own diagram from its YAML text; a task's result depends only on
the task, so it is the same serially, on a local cluster and in any order.

``run_tasks(function, tasks)`` runs them

- by default on a Dask distributed ``LocalCluster`` of worker processes started for the
  campaign (``workers`` of them, default ``os.cpu_count()``, one thread each, no
  dashboard, quiet logs), shut down at the end; spawned from this process, the workers
  import with its ``sys.path`` (a model's module found here is found there);
- with ``scheduler=ADDRESS`` on an existing Dask cluster (``dask scheduler`` and
  ``dask worker ADDRESS`` on the machines; every worker needs fdi_drake and Drake
  importable, and the package of a model from outside fdi_drake: the workers resolve the
  scenario's ``model:`` again); an unreachable scheduler is an :class:`EngineError`;
- with ``workers=1`` (and no scheduler) serially in this process, without Dask: the
  cheapest way to run a few tasks, and what a debugger can step into.

A tqdm progress bar on stderr counts the finished tasks (``progress=False``: none).
"""

import logging
import numbers
import os
import socket
import sys

from tqdm import tqdm

#: Seconds to wait for an existing scheduler before giving up.
CONNECT_TIMEOUT_S = 10.0


class EngineError(RuntimeError):
    """A campaign could not run where asked. ``str()`` is one line,
    ``"<setting>: <problem>"``; `setting` (``scheduler``, ``workers``) is kept too."""

    def __init__(self, setting, problem):
        self.setting, self.problem = setting, problem
        super().__init__(" ".join(f"{setting}: {problem}".split()))


def _check_workers(workers):
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise EngineError("workers", f"must be an integer >= 1, got {workers!r}")
    return int(workers)


def _unreachable(address, e):
    reason = " ".join(str(e).split()) or type(e).__name__
    if len(reason) > 160:
        reason = reason[:157] + "..."
    return EngineError("scheduler", f"cannot reach the Dask scheduler at {address!r}: "
                                    f"{reason}")


def probe_scheduler(address, timeout=CONNECT_TIMEOUT_S):
    """Raise EngineError (one line) unless `address` is a valid Dask address whose TCP
    port accepts connections: a cheap check before anything is printed or started."""
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    try:
        scheme, location = parse_address(address)
        if scheme == "tcp":
            host, port = parse_host_port(location)
            socket.create_connection((host, port), timeout=timeout).close()
    except (OSError, ValueError, TypeError) as e:
        raise _unreachable(address, e) from None


def connect(address, timeout=CONNECT_TIMEOUT_S):
    """A Dask ``Client`` of the scheduler at `address`, or EngineError in one line.

    The address is probed first (:func:`probe_scheduler`): a Client that fails to
    connect lingers until interpreter exit (its ``__del__`` waits 20 s to close)."""
    from dask.distributed import Client

    probe_scheduler(address, timeout)
    try:
        return Client(address, timeout=f"{timeout:g}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as e:
        raise _unreachable(address, e) from None


def _local_client(workers):
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None, silence_logs=logging.ERROR)
    return Client(cluster, set_as_default=False), cluster


def run_tasks(function, tasks, *, workers=None, scheduler=None, description="",
              progress=True, on_result=None, cache=None):
    """``[function(*task) for task in tasks]``, computed in parallel (see the module
    docstring for where), in the order of `tasks`.

    `function` must be a module-level function (Dask sends it by reference) and each task
    a tuple of picklable plain data. `on_result(index, result)` is called in this process
    as each task finishes (in completion order). An exception in a task is raised here
    (the other tasks are cancelled). `cache`: a ``task_cache.TaskCache``; a task stored in
    it is not run again (its stored result counts as finished first), and each task that
    finishes is stored as it finishes.
    """
    tasks = [tuple(task) for task in tasks]
    if not tasks:
        return []
    if cache is not None:
        return _run_cached(function, tasks, cache, on_result, dict(
            workers=workers, scheduler=scheduler, description=description,
            progress=progress))
    workers = _check_workers(workers)
    serial = scheduler is None and workers == 1
    # Connect (or start the cluster) before drawing the bar: a failure is then one line.
    client, cluster = (None, None) if serial else (
        (connect(scheduler), None) if scheduler is not None
        else _local_client(min(workers, len(tasks))))
    bar = tqdm(total=len(tasks), desc=description or None, file=sys.stderr,
               disable=not progress, unit="run", dynamic_ncols=True)
    results = [None] * len(tasks)

    def finished(index, result):
        results[index] = result
        if on_result is not None:
            on_result(index, result)
        bar.update(1)

    try:
        if serial:
            for index, task in enumerate(tasks):
                finished(index, function(*task))
        else:
            _run_on_dask(client, function, tasks, finished)
        return results
    finally:
        bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def _run_cached(function, tasks, cache, on_result, engine):
    keys = [cache.key(function, task) for task in tasks]
    results, todo = [None] * len(tasks), []
    for index, key in enumerate(keys):
        found, result = cache.get(key)
        if found:
            results[index] = result
            if on_result is not None:
                on_result(index, result)
        else:
            todo.append(index)

    def finished(position, result):
        index = todo[position]
        cache.put(keys[index], result)
        results[index] = result
        if on_result is not None:
            on_result(index, result)

    run_tasks(function, [tasks[i] for i in todo], on_result=finished, **engine)
    return results


def _run_on_dask(client, function, tasks, finished):
    from dask.distributed import as_completed

    # pure=False: two equal tasks are still two runs (never deduplicated by Dask).
    futures = [client.submit(function, *_scattered(client, task), pure=False)
               for task in tasks]
    index = {future.key: i for i, future in enumerate(futures)}
    try:
        for future in as_completed(futures, loop=client.loop):
            finished(index[future.key], future.result())
    except BaseException:
        client.cancel(futures)
        raise


#: Task arguments of these types go in the task itself; any other (a recorded log, a
#: replay's arrays: megabytes) is scattered to the workers first, as Dask asks of large
#: data instead of a task graph that carries it (and warns of).
_INLINE = (str, bytes, int, float, bool, type(None))


def _scattered(client, task):
    # one object each: scatter([a]), since scatter(a) of a list scatters its elements
    return [a if isinstance(a, _INLINE) else client.scatter([a], hash=False)[0]
            for a in task]


__all__ = ["CONNECT_TIMEOUT_S", "EngineError", "connect", "probe_scheduler", "run_tasks"]
