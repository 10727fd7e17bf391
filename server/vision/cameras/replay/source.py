"""Recorded skeletons played back as a skeleton source, paced and looped: OpenPose JSON
frames, or one take at its own frame rate (server/vision/takes.py)."""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence
from pathlib import Path

from server.jsonfile import read_json
from server.vision.cameras.base import Pacer, SkeletonSource
from server.vision.openpose_json import iter_json_files, read_openpose
from server.vision.skeleton import Skeleton
from server.vision.takes import Take, TakeError, is_take, parse_take


class ReplaySource(SkeletonSource):
    """OpenPose JSON frames (a folder, one file, or a list of files) played at ``fps``."""

    def __init__(
        self, paths: Path | Sequence[Path], *, fps: float = 15.0, loop: bool = True
    ) -> None:
        """Args:
        paths: a folder (its JSON files, sorted), a file, or a list of files.
        fps: frames per second.
        loop: start over after the last frame.

        Raises:
            ValueError: no JSON file found, or one cannot be read (the message names it).
        """
        items = [paths] if isinstance(paths, Path) else list(paths)
        self._frames: list[list[Skeleton]] = []
        for path in iter_json_files(items):
            try:
                self._frames.append(read_openpose(path))
            except ValueError as exc:
                raise ValueError(f"replay: {exc}") from exc
        if not self._frames:
            raise ValueError(f"replay: no OpenPose JSON file in {', '.join(map(str, items))}")
        self._start(fps, loop)

    def _start(self, fps: float, loop: bool) -> None:
        self._loop = loop
        self._index = 0
        self._stop = threading.Event()
        self._pacer = Pacer(fps, self._stop)

    @classmethod
    def of_take(cls, take: Take, *, loop: bool = True) -> ReplaySource:
        """A take's frames at the take's own rate (a frame without anybody gives nobody)."""
        source = cls.__new__(cls)
        source._frames = [[] if sk is None else [sk] for sk in take.frames]
        source._start(take.fps, loop)
        return source

    @classmethod
    def open_path(cls, path: Path, *, fps: float, loop: bool = True) -> ReplaySource:
        """A take file at its own rate, else OpenPose JSON frames (a folder or a file) at
        ``fps``.

        Raises:
            ValueError: nothing readable there (the message names the file).
        """
        if path.is_file():
            try:
                doc = read_json(path)
            except ValueError as exc:
                raise ValueError(f"replay: {path}: {exc}") from exc
            if is_take(doc):
                try:
                    return cls.of_take(parse_take(path, doc), loop=loop)
                except TakeError as exc:
                    raise ValueError(f"replay: {exc}") from exc
        return cls(path, fps=fps, loop=loop)

    @property
    def connected(self) -> bool:
        """Frames remain (always, when looping)."""
        return self._loop or self._index < len(self._frames)

    def stop(self) -> None:
        """Wake a waiting reader."""
        self._stop.set()

    def wait_skeletons(self, timeout: float) -> tuple[float, list[Skeleton]] | None:
        """The next frame's skeletons, paced at ``fps``."""
        if self._index >= len(self._frames):
            if not self._loop:
                self._stop.wait(timeout)
                return None
            self._index = 0
        if not self._pacer.wait_turn(timeout):
            return None
        frame = self._frames[self._index]
        self._index += 1
        return time.monotonic(), frame
