"""Serving the studio on a local address (werkzeug, threaded; its request log on the
terminal), opening the browser, and cancelling a run that is still going at the end."""

from __future__ import annotations

import errno
import logging
import os
import socket
import sys
import threading
import webbrowser
from pathlib import Path
from typing import TextIO

from pymoo_sgr.core.errors import SGRError
from pymoo_sgr.studio.app import Studio

#: Requests the page makes all the time (its callbacks, its scripts): logged only when they
#: fail, so that the terminal shows the pages, downloads, runs and errors.
ROUTINE = ("/_dash-update-component", "/_dash-component-suites/", "/_dash-layout",
           "/_dash-dependencies", "/_favicon.ico", "/assets/")


def quiet_routine(record: logging.LogRecord) -> bool:
    """A log filter: False for a successful routine request (see :data:`ROUTINE`)."""
    text = record.getMessage()
    return not (any(f" {r}" in text for r in ROUTINE) and '" 200 ' in text)


def serve(out: Path, host: str = "127.0.0.1", port: int = 8050, browser: bool = True,
          stream: TextIO | None = None) -> None:
    """Serve the studio until interrupted; ``port`` 0 takes a free one. Prints the address
    on ``stream`` (stdout) as ``pymoo-sgr studio: http://HOST:PORT/``."""
    from werkzeug.serving import make_server

    stream = stream or sys.stdout
    studio = Studio(out)
    log = logging.getLogger("werkzeug")
    if not log.handlers:  # the request log on the terminal (stderr)
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("%(message)s"))
        handler.addFilter(quiet_routine)
        log.addHandler(handler)
        log.setLevel(logging.INFO)
    try:  # bound here, so that a taken port is our message (werkzeug would exit)
        sock = socket.create_server((host, port), family=socket.AF_INET6 if ":" in host
                                    else socket.AF_INET)
    except OSError as exc:  # the port is taken, the address is not this computer's, ...
        hint = " (choose another with --port; 0 takes any free one)" if isinstance(
            exc, PermissionError) or exc.errno in (errno.EADDRINUSE, errno.EACCES) else ""
        why = os.strerror(exc.errno) if exc.errno else str(exc)
        raise SGRError(f"cannot serve on {host} port {port}: {why}{hint}") from None
    bound = sock.getsockname()[1]  # the free one, for port 0
    server = make_server(host, bound, studio.app.server, threaded=True, fd=sock.fileno())
    shown = f"[{host}]" if ":" in host else host
    url = f"http://{shown}:{bound}/"
    print(f"pymoo-sgr studio: {url}  (writes into {studio.out}; Ctrl-C stops it)",
          file=stream, flush=True)
    if host not in ("127.0.0.1", "localhost", "::1"):
        print(f"pymoo-sgr studio: warning: serving on {host}: anyone who can reach this "
              "address can use the studio and start runs (it has no login)", file=sys.stderr,
              flush=True)
    if browser:
        threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()
    try:
        server.serve_forever()  # werkzeug's: returns on Ctrl-C
    finally:
        studio.runs.shutdown()
        server.server_close()
    print("pymoo-sgr studio: stopped", file=sys.stderr, flush=True)
