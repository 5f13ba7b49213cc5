"""Finished tasks kept on disk (``app.task_cache``): an interrupted campaign resumes with
only the tasks it had not finished."""

import math
from pathlib import Path

import pytest

from fdi_drake.app.engine import run_tasks
from fdi_drake.app.task_cache import TaskCache


def _logged_hypot(folder, x, y):
    """math.hypot, leaving a file per call in `folder` (how many times it ran); fails on
    x < 0, as a run that stops the campaign."""
    if x < 0:
        raise RuntimeError("stopped")
    Path(folder, f"{x}-{y}-{len(list(Path(folder).iterdir()))}").touch()
    return math.hypot(x, y)


def test_stored_tasks_are_not_run_again_and_new_ones_are(tmp_path):
    calls = tmp_path / "calls"
    calls.mkdir()
    cache = TaskCache(tmp_path / "cache")
    tasks = [(str(calls), 3.0, 4.0), (str(calls), 5.0, 12.0)]
    assert run_tasks(_logged_hypot, tasks, workers=1, progress=False, cache=cache) \
        == [5.0, 13.0]
    assert cache.count() == 2 and len(list(calls.iterdir())) == 2
    seen = []
    again = run_tasks(_logged_hypot, [*tasks, (str(calls), 8.0, 15.0)], workers=1,
                      progress=False, cache=cache, on_result=lambda i, r: seen.append(i))
    assert again == [5.0, 13.0, 17.0] and sorted(seen) == [0, 1, 2]
    assert len(list(calls.iterdir())) == 3          # only the new task ran
    assert not list((tmp_path / "cache").glob("*.tmp"))


def test_an_interrupted_campaign_resumes_with_what_it_had_not_finished(tmp_path):
    calls = tmp_path / "calls"
    calls.mkdir()
    cache = TaskCache(tmp_path / "cache")
    tasks = [(str(calls), 3.0, 4.0), (str(calls), 6.0, 8.0), (str(calls), -1.0, 0.0)]
    with pytest.raises(RuntimeError, match="stopped"):
        run_tasks(_logged_hypot, tasks, workers=1, progress=False, cache=cache)
    assert cache.count() == 2
    tasks[2] = (str(calls), 9.0, 12.0)
    assert run_tasks(_logged_hypot, tasks, workers=1, progress=False, cache=cache) \
        == [5.0, 10.0, 15.0]
    assert len(list(calls.iterdir())) == 3


def test_a_key_names_the_function_and_the_task_and_clear_removes_everything(tmp_path):
    cache = TaskCache(tmp_path / "cache")
    assert cache.key(math.hypot, (3.0, 4.0)) == cache.key(math.hypot, [3.0, 4.0])
    assert cache.key(math.hypot, (3.0, 4.0)) != cache.key(math.hypot, (4.0, 3.0))
    assert cache.key(math.hypot, (3.0, 4.0)) != cache.key(math.atan2, (3.0, 4.0))
    assert cache.get(cache.key(math.hypot, (1.0,))) == (False, None)
    cache.put("k", {"a": [1, 2]})
    assert cache.get("k") == (True, {"a": [1, 2]})
    (tmp_path / "cache" / "broken.pkl").write_bytes(b"\x80\x04not a pickle")
    assert cache.get("broken") == (False, None)
    cache.clear()
    assert not (tmp_path / "cache").exists() and cache.count() == 0
