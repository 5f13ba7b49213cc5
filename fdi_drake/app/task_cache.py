"""Finished tasks of a long campaign kept on disk, so that an interrupted run resumes.

``TaskCache(directory)`` stores each finished task's result as one pickle named by a hash
of the function, the task and the fdi-drake version (`key`): a task whose function, data
or code version differ is a different task. A result is written to a temporary file
and renamed, so a run killed mid-write leaves no half-written result. ``engine.run_tasks``
takes one (``cache=``): the tasks found are not run again. The caller removes the
directory once its outputs are written (`clear`).
"""

import hashlib
import os
import pickle
import shutil
import tempfile
from pathlib import Path


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("fdi-drake")
    except PackageNotFoundError:
        return "unknown"


class TaskCache:
    """Results of finished tasks under `directory` (created on the first `put`)."""

    def __init__(self, directory):
        self.directory = Path(directory)
        self._version = _version()

    def key(self, function, task) -> str:
        payload = pickle.dumps((self._version, function.__module__, function.__qualname__,
                                tuple(task)), protocol=4)
        return hashlib.sha256(payload).hexdigest()

    def _path(self, key) -> Path:
        return self.directory / f"{key}.pkl"

    def get(self, key):
        """(True, result) for a stored task, else (False, None); an unreadable file (a
        disk that filled up) counts as not stored."""
        try:
            with open(self._path(key), "rb") as f:
                return True, pickle.load(f)
        except (OSError, pickle.UnpicklingError, EOFError):
            return False, None

    def put(self, key, result) -> None:
        self.directory.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=self.directory, suffix=".tmp")
        try:
            with os.fdopen(handle, "wb") as f:
                pickle.dump(result, f, protocol=4)
            os.replace(temporary, self._path(key))
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise

    def count(self) -> int:
        """How many results are stored."""
        return len(list(self.directory.glob("*.pkl"))) if self.directory.is_dir() else 0

    def clear(self) -> None:
        shutil.rmtree(self.directory, ignore_errors=True)


__all__ = ["TaskCache"]
