"""The files a user hands cgconform (conformance vectors, known deviations, records): read and
checked on load, so that a malformed one is a usage error (exit 2) naming the file, the JSON path
and the rule it breaks, never a traceback and never silence."""
from __future__ import annotations

import json
from pathlib import Path


class InputFileError(ValueError):
    """A file cgconform cannot use; the message names the file, where in it, and the rule broken."""


def read_json(path, what: str, data: bytes | None = None):
    """The JSON in ``path`` (``data``: its bytes, already read); InputFileError when it cannot be
    read or is not JSON (a truncated file: the line and column where it stops making sense)."""
    try:
        text = (Path(path).read_bytes() if data is None else data).decode("utf-8")
    except OSError as e:
        raise InputFileError(f"{what} {path}: cannot be read: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise InputFileError(f"{what} {path}: not UTF-8 text (byte {e.start})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputFileError(f"{what} {path}: not valid JSON (truncated?): {e.msg} at line {e.lineno}, "
                             f"column {e.colno}") from None


def validator(schema: dict):
    """A Draft 2020-12 validator for ``schema`` (build it once: it is reused for every file)."""
    from jsonschema import Draft202012Validator

    return Draft202012Validator(schema)


def schema_error(check, doc) -> str | None:
    """None when ``doc`` is valid; else its most relevant violation as "<JSON path>: <message>
    (schema rule <keyword path>)"."""
    from jsonschema.exceptions import best_match

    err = best_match(check.iter_errors(doc))
    if err is None:
        return None
    msg = err.message if len(err.message) <= 240 else err.message[:240] + " ..."
    return f"{err.json_path}: {msg} (schema rule {'/'.join(map(str, err.schema_path))})"
