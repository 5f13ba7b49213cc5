"""Writing results: all files of an output folder at once, one file whole, and JSON
without NaN."""

import json
import math
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path


def json_safe(value):
    """NaN and inf are not JSON: write them as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def json_text(value):
    return json.dumps(json_safe(value), indent=2) + "\n"


def yaml_line(mapping) -> str:
    """A mapping as one YAML line (flow style, keys in order): a fragment to paste."""
    import yaml

    return yaml.safe_dump(mapping, sort_keys=False, default_flow_style=None,
                          width=1 << 20).strip()


def write_numbers_and_table(out_dir, json_name, numbers, markdown_name, lines):
    """`numbers` as JSON and `lines` as Markdown, both moved into `out_dir` at once."""
    with staged_folder(out_dir) as folder:
        (folder / json_name).write_text(json_text(numbers))
        (folder / markdown_name).write_text("\n".join(lines) + "\n")


@contextmanager
def staged_folder(out_dir):
    """Yield a fresh folder beside `out_dir` to write into; when the block ends without
    an error its files are moved into `out_dir`, else the folder is removed. So an
    interrupted or failed write leaves no half-written output."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        yield staging
        if out_dir.exists():
            for item in staging.iterdir():
                os.replace(item, out_dir / item.name)
            staging.rmdir()
        else:
            os.replace(staging, out_dir)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def write_file_whole(path, text):
    """`text` into the file `path`, whole or not at all: a temporary file beside it,
    renamed over it."""
    path = Path(path)
    handle, staging = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.resolve().parent)
    try:
        with os.fdopen(handle, "w") as f:
            f.write(text)
        os.replace(staging, path)
    finally:
        if os.path.exists(staging):
            os.unlink(staging)
