"""Progress lines on the user's terminal while a long tool runs.

The rules send a stage's output to its log (logs/<scene>/<rule>.log), so a running tool would
show nothing for minutes. ``Progress.line`` writes one short line (stage, time reached / end
time, step, SRF trial, ...) to the controlling terminal (/dev/tty) when there is one, at most
every ``interval`` seconds per stage, and nothing else: no progress display replaces an error
message (a failed stage still prints its log's last lines: workflow/rules/common.smk STAGE_LINE)
and the logs keep every line. Off without a terminal (CI, a batch job) or with
SLIDECHAIN_PROGRESS=0; SLIDECHAIN_PROGRESS_INTERVAL sets the seconds between lines.
"""
from __future__ import annotations

import os
import time


class Progress:
    def __init__(self, stage: str, interval: float | None = None):
        self.stage = stage
        # SLIDECHAIN_PROGRESS_INTERVAL (s) overrides the default of 5 s between lines of a stage
        self.interval = float(os.environ.get("SLIDECHAIN_PROGRESS_INTERVAL", 5.0)) if interval is None else interval
        self.last = 0.0
        self.tty = None
        if os.environ.get("SLIDECHAIN_PROGRESS", "1") != "0":
            try:
                self.tty = open("/dev/tty", "w")
            except OSError:
                self.tty = None

    def line(self, text: str, force: bool = False) -> None:
        if self.tty is None:
            return
        now = time.monotonic()
        if not force and now - self.last < self.interval:
            return
        self.last = now
        try:
            self.tty.write(f"[{self.stage}] {text}\n")
            self.tty.flush()
        except OSError:
            self.tty = None

    def close(self) -> None:
        if self.tty is not None:
            try:
                self.tty.close()
            except OSError:
                pass
            self.tty = None
