"""Where the server is and which token it wants, found as the granlab CLI finds them: the
argument, then GRANLAB_SERVER (GRANLAB_TOKEN_FILE, GRANLAB_TOKEN), then
~/.config/granlab/config.json ("server", "token_file"), then http://127.0.0.1:8765."""
from __future__ import annotations

import json
import os
import re
from typing import Any, Dict, Optional, Tuple

from .errors import InvalidArgument

DEFAULT_SERVER = "http://127.0.0.1:8765"


def _config() -> Tuple[Dict[str, Any], str]:
    path = os.path.join(os.path.expanduser("~"), ".config", "granlab", "config.json")
    if not os.path.exists(path):
        return {}, path
    try:
        with open(path) as f:
            config = json.load(f)
    except (OSError, ValueError) as e:
        raise InvalidArgument(path, "unreadable", f"a JSON object ({e})") from e
    if not isinstance(config, dict):
        raise InvalidArgument(path, type(config).__name__, "a JSON object")
    for key in ("server", "token_file"):
        if key in config and not isinstance(config[key], str):
            raise InvalidArgument(f"{path}: {key}", config[key], "a string")
    return config, path


def check_server(url: str, source: str) -> str:
    if not re.fullmatch(r"http://[^/:\s]+(:\d+)?/?", url):
        raise InvalidArgument(source, url, "http://HOST[:PORT], e.g. http://127.0.0.1:8765")
    return url.rstrip("/")


def read_token(path: str, source: str) -> str:
    try:
        with open(path) as f:
            token = f.readline().strip()
    except OSError as e:
        raise InvalidArgument(source, path, f"a readable file holding the token ({e.strerror})") from e
    if not token:
        raise InvalidArgument(source, path, "a file whose first line is the token")
    return token


def resolve(server: Optional[str], token: Optional[str]) -> Tuple[str, Optional[str]]:
    config, path = _config()
    if server:
        url = check_server(server, "server")
    elif os.environ.get("GRANLAB_SERVER"):
        url = check_server(os.environ["GRANLAB_SERVER"], "GRANLAB_SERVER")
    elif "server" in config:
        url = check_server(config["server"], f"{path}: server")
    else:
        url = DEFAULT_SERVER
    if token is None:
        if os.environ.get("GRANLAB_TOKEN_FILE"):
            token = read_token(os.environ["GRANLAB_TOKEN_FILE"], "GRANLAB_TOKEN_FILE")
        elif os.environ.get("GRANLAB_TOKEN"):
            token = os.environ["GRANLAB_TOKEN"]
        elif "token_file" in config:
            token = read_token(config["token_file"], f"{path}: token_file")
    return url, token


_UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}


def _with_unit(value: Any, name: str, units: Dict[str, float], default: str,
               allowed: str) -> float:
    """A number, or a text of a number and one of `units` (`default` when none) -> the number
    times the unit's factor."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, str):
        m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)\s*(%s)?\s*" % "|".join(units),
                         value)
        if m:
            return float(m.group(1)) * units[m.group(2) or default]
    raise InvalidArgument(name, value, allowed)


def length(value: Any, name: str) -> float:
    """3cm, "30mm", 0.03 (m) -> metres > 0."""
    metres = _with_unit(value, name, _UNITS, "m", "a length such as 3cm, 30mm or 0.03 (m)")
    if not metres > 0 or metres != metres or metres == float("inf"):
        raise InvalidArgument(name, value, "a length > 0")
    return metres


def fraction(value: Any, name: str) -> float:
    """ "2%" or 0.02 -> 0.02."""
    if isinstance(value, str):
        m = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*%\s*", value)
        if not m:
            raise InvalidArgument(name, value, "a fraction such as 2% or 0.02")
        x = float(m.group(1)) / 100
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        x = float(value)
    else:
        raise InvalidArgument(name, value, "a fraction such as 2% or 0.02")
    if not 0 < x < 0.5:
        raise InvalidArgument(name, value, "between 0 and 50 %")
    return x


_SECONDS = {"s": 1.0, "m": 60.0, "h": 3600.0, "d": 86400.0}


def duration(value: Any, name: str) -> float:
    """ "90d", "12h", "30m", "45s" or seconds -> seconds >= 0, as the CLI reads them."""
    seconds = _with_unit(value, name, _SECONDS, "s",
                         "a duration such as 90d, 12h, 30m, 45s or seconds")
    if not seconds >= 0 or seconds == float("inf"):
        raise InvalidArgument(name, value, "a duration >= 0")
    return seconds
