"""Files of the Studio's folder: every path a request names is confined to it.

In: the folder given to `hindsight studio` and paths relative to it, as a browser sends them. Out:
resolved paths inside the folder (never outside it, through `..`, an absolute path or a symbolic
link), the folder's missions, maps and scenarios, and text read or written with a size cap. Every
refusal is a `FileRefused` with a message for the user; nothing here raises on bad input otherwise.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

from hindsight.compiler.files import resolved

MAX_FILE_BYTES = 1_000_000  # a mission, map or scenario is a few kilobytes
MAX_LISTED = 2_000  # files listed per kind, so a huge folder cannot stall the page
MAX_WALKED = 5_000  # directories looked into when listing
KINDS = {"spec": ".spec", "map": ".map.yaml", "scenario": ".scenario.yaml"}
_SKIPPED_DIRS = frozenset({".git", ".venv", "node_modules", "__pycache__", "build", "golden"})


class FileRefused(Exception):
    """A path or file the Studio will not touch, with the reason (shown to the user)."""


@dataclass(frozen=True, slots=True)
class Folder:
    """The root every file of a Studio session lives in (resolved once, symbolic links followed)."""

    root: Path

    @staticmethod
    def at(path: str | Path) -> Folder:
        """Return the folder at a path, which must be an existing directory."""
        root = resolved(path)
        if not root.is_dir():
            raise FileRefused(f"'{path}' is not a directory")
        return Folder(root)

    def resolve(self, relative: str, *, kind: str | None = None) -> Path:
        """Return the path of `relative` inside the folder, or refuse it (outside, odd, wrong kind)."""
        if not isinstance(relative, str) or not relative or len(relative) > 500:
            raise FileRefused("a file path is required")
        if "\x00" in relative or "\\" in relative:
            raise FileRefused(f"'{relative[:80]}' is not a path the Studio accepts")
        pure = Path(relative)
        if pure.is_absolute() or ".." in pure.parts:
            raise FileRefused(f"'{relative[:80]}' is outside the Studio's folder")
        if kind is not None and not relative.endswith(KINDS[kind]):
            raise FileRefused(f"'{relative[:80]}' is not a {KINDS[kind]} file")
        path = resolved(self.root / pure)  # follows symbolic links: an escape shows up here
        if not path.is_relative_to(self.root):
            raise FileRefused(f"'{relative[:80]}' leads outside the Studio's folder")
        return path

    def relative(self, path: Path) -> str:
        """Return a path inside the folder as the browser names it (posix, relative)."""
        return resolved(path).relative_to(self.root).as_posix()

    def contains(self, path: Path) -> bool:
        """Return whether a path (after following links) lies inside the folder."""
        return resolved(path).is_relative_to(self.root)

    def read(self, relative: str, *, kind: str | None = None) -> str:
        """Return a file's text (UTF-8, at most MAX_FILE_BYTES), or refuse it."""
        return self.read_path(self.resolve(relative, kind=kind))

    def read_path(self, path: Path) -> str:
        """Return the text of a resolved path, confined and capped like `read`."""
        if not self.contains(path):
            raise FileRefused(f"'{path.name}' is outside the Studio's folder")
        try:
            if not path.is_file():
                raise FileRefused(f"'{self._shown(path)}' does not exist")
            if path.stat().st_size > MAX_FILE_BYTES:
                raise FileRefused(f"'{self._shown(path)}' is larger than {MAX_FILE_BYTES} bytes")
            return path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            raise FileRefused(f"'{self._shown(path)}' is not UTF-8 text") from None
        except OSError as error:
            raise FileRefused(f"cannot read '{self._shown(path)}': {error.strerror or error}") from None

    def write(self, relative: str, text: str, *, kind: str) -> Path:
        """Write a file atomically (a temporary file renamed over it); refuse paths outside the folder."""
        path = self.resolve(relative, kind=kind)
        data = text.encode("utf-8")
        if len(data) > MAX_FILE_BYTES:
            raise FileRefused(f"the text is larger than {MAX_FILE_BYTES} bytes")
        if not path.parent.is_dir():
            raise FileRefused(f"the folder of '{relative[:80]}' does not exist")
        handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
            if path.exists():
                os.chmod(temporary, path.stat().st_mode & 0o777)
            os.replace(temporary, path)
        except OSError as error:
            Path(temporary).unlink(missing_ok=True)
            raise FileRefused(f"cannot write '{relative[:80]}': {error.strerror or error}") from None
        return path

    def listing(self) -> dict[str, list[str]]:
        """Return the folder's missions, maps and scenarios (relative paths, sorted)."""
        found: dict[str, list[str]] = {kind: [] for kind in KINDS}
        for walked, (directory, subdirectories, names) in enumerate(os.walk(self.root)):
            if walked >= MAX_WALKED:
                break
            subdirectories[:] = sorted(d for d in subdirectories if d not in _SKIPPED_DIRS and d[0] != ".")
            base = Path(directory)
            for name in sorted(names):
                for kind, suffix in KINDS.items():
                    path = base / name
                    if name.endswith(suffix) and len(found[kind]) < MAX_LISTED and self.contains(path):
                        found[kind].append(self.relative(path))
        return {kind: sorted(paths) for kind, paths in found.items()}

    def _shown(self, path: Path) -> str:
        return self.relative(path) if self.contains(path) else path.name
