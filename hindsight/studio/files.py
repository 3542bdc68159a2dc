"""Files of the Studio's folder: every path a request names is confined to it.

In: the folder given to `hindsight studio` and paths relative to it, as a browser sends them. Out:
resolved paths inside the folder (never outside it, through `..`, an absolute path or a symbolic
link), the folder's missions, maps and scenarios, and text read, written, created, renamed or deleted.
Reading goes through `compiler.files` (the reader every command uses) with the folder as its root and
its size cap (`HINDSIGHT_MAX_FILE_MB`, 16 MiB by default); writing is held to the same cap. Every
refusal is a `FileRefused` with a message for the user; nothing here raises on bad input otherwise.
"""

from __future__ import annotations

import os
import posixpath
import tempfile
from dataclasses import dataclass
from pathlib import Path

from hindsight.compiler import files
from hindsight.compiler.files import resolved

MAX_LISTED = 2_000  # files listed per kind, so a huge folder cannot stall the page
MAX_WALKED = 5_000  # directories looked into when listing
KINDS = {"spec": ".spec", "map": ".map.yaml", "scenario": ".scenario.yaml"}
_SKIPPED_DIRS = frozenset({".git", ".venv", "node_modules", "__pycache__", "build", "golden"})


class FileRefused(Exception):
    """A path or file the Studio will not touch, with the reason (shown to the user)."""


@dataclass(frozen=True, slots=True)
class Folder:
    """The root every file of a Studio session lives in (resolved once, symbolic links followed), and
    the reading limits of `compiler.files` with that root."""

    root: Path
    limits: files.ReadLimits

    @staticmethod
    def at(path: str | Path) -> Folder:
        """Return the folder at a path, which must be an existing directory."""
        root = resolved(path)
        if not root.is_dir():
            raise FileRefused(f"'{path}' is not a directory")
        try:
            limits = files.limits_from_environment(root)
        except files.LimitsError as error:
            raise FileRefused(str(error)) from None
        return Folder(root, limits)

    @property
    def max_bytes(self) -> int:
        """The largest file the Studio reads or writes (the cap of every command)."""
        return self.limits.max_bytes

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
        """Return a file's text (UTF-8, within the cap), or refuse it."""
        return self.read_path(self.resolve(relative, kind=kind))

    def read_path(self, path: Path) -> str:
        """Return the text of a path through `compiler.files.read_text`, confined to the folder."""
        try:
            return self.read_referenced(path)
        except files.FileProblem as problem:
            raise FileRefused(problem.message) from None
        except FileNotFoundError:
            raise FileRefused(f"'{self._shown(path)}' does not exist") from None
        except OSError as error:
            raise FileRefused(f"cannot read '{self._shown(path)}': {error.strerror or error}") from None

    def read_referenced(self, path: Path) -> str:
        """Read a file a mission or scenario refers to, as `compiler.files.read_referenced` does with the
        folder as the root; a `FileProblem` names the file as the folder sees it (not its full path)."""
        target = path if path.is_absolute() else self.root / path
        try:
            return files.read_text(target, self.limits, confined=True)
        except files.FileProblem as problem:
            shown = self._shown(target) if problem.code != "path-outside-root" else path.as_posix()
            message = (
                f"'{shown}' is outside the Studio's folder"
                if problem.code == "path-outside-root"
                else problem.message.replace(f"'{target}'", f"'{shown}'")
            )
            raise files.FileProblem(problem.code, shown, message) from None

    def write(self, relative: str, text: str, *, kind: str, exclusive: bool = False) -> Path:
        """Write a file atomically (a temporary file renamed over it); refuse paths outside the folder,
        and (`exclusive`) a file that exists already."""
        path = self.resolve(relative, kind=kind)
        data = text.encode("utf-8")
        if len(data) > self.max_bytes:
            raise FileRefused(f"the text is larger than {self.max_bytes} bytes")
        if not path.parent.is_dir():
            raise FileRefused(f"the folder of '{relative[:80]}' does not exist")
        if exclusive and (path.exists() or path.is_symlink()):
            raise FileExists(f"'{relative[:80]}' exists already")
        handle, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
            if path.exists():
                os.chmod(temporary, path.stat().st_mode & 0o777)
            if exclusive:
                os.link(temporary, path)  # fails if the file appeared meanwhile: nothing is replaced
                os.unlink(temporary)
            else:
                os.replace(temporary, path)
        except FileExistsError:
            Path(temporary).unlink(missing_ok=True)
            raise FileExists(f"'{relative[:80]}' exists already") from None
        except OSError as error:
            Path(temporary).unlink(missing_ok=True)
            raise FileRefused(f"cannot write '{relative[:80]}': {error.strerror or error}") from None
        return path

    def rename(self, relative: str, target: str) -> Path:
        """Rename a file inside the folder to a new name of the same kind; never over an existing file."""
        kind = kind_of(relative)
        source = self._own_file(relative, kind)
        if kind_of(target) != kind:
            raise FileRefused(f"'{target[:80]}' must end in {KINDS[kind]}, as '{relative[:80]}' does")
        destination = self.resolve(target, kind=kind)
        if not destination.parent.is_dir():
            raise FileRefused(f"the folder of '{target[:80]}' does not exist")
        try:
            os.link(source, destination)  # refuses an existing target, unlike rename(2)
            os.unlink(source)
        except FileExistsError:
            raise FileExists(f"'{target[:80]}' exists already") from None
        except OSError as error:
            raise FileRefused(f"cannot rename '{relative[:80]}': {error.strerror or error}") from None
        return destination

    def delete(self, relative: str) -> None:
        """Delete a mission, map or scenario of the folder (not a symbolic link, not a directory)."""
        path = self._own_file(relative, kind_of(relative))
        try:
            path.unlink()
        except OSError as error:
            raise FileRefused(f"cannot delete '{relative[:80]}': {error.strerror or error}") from None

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

    def missions_of(self, scenarios: list[str]) -> dict[str, str | None]:
        """Return, for each scenario, the mission (`spec:`) it runs as a folder path, or None when it names
        none that can be read here (the scenario reader reports why when it runs)."""
        import yaml

        runs: dict[str, str | None] = {}
        for scenario in scenarios[:MAX_LISTED]:
            try:
                data = yaml.safe_load(self.read(scenario, kind="scenario"))
            except (FileRefused, yaml.YAMLError):
                data = None
            spec = data.get("spec") if isinstance(data, dict) else None
            if isinstance(spec, str):
                joined = posixpath.normpath(posixpath.join(posixpath.dirname(scenario), spec))
                runs[scenario] = joined if not joined.startswith("../") else None
            else:
                runs[scenario] = None
        return runs

    def _own_file(self, relative: str, kind: str) -> Path:
        """Return a regular file of the folder named directly (a symbolic link is left alone)."""
        path = self.resolve(relative, kind=kind)
        if (self.root / relative).is_symlink():
            raise FileRefused(f"'{relative[:80]}' is a symbolic link: the Studio leaves it alone")
        if not path.is_file():
            raise FileRefused(f"'{relative[:80]}' does not exist")
        return path

    def _shown(self, path: Path) -> str:
        return self.relative(path) if self.contains(path) else path.name


class FileExists(FileRefused):
    """The file a create, a `Save as` or a rename would make exists already."""


def kind_of(path: str) -> str:
    """Return the kind (spec, map, scenario) of a path by its suffix, or refuse it."""
    if isinstance(path, str):
        for kind, suffix in KINDS.items():
            if path.endswith(suffix):
                return kind
    raise FileRefused(f"the Studio opens {', '.join(KINDS.values())} files only")
