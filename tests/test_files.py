"""compiler.files: what Hindsight refuses to read, and why, in one sentence each."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from hindsight.compiler.files import FileProblem, ReadLimits, confine, limits_from_environment, read_text


def test_a_regular_text_file_is_read(tmp_path: Path) -> None:
    path = tmp_path / "a.spec"
    path.write_text("Visit kitchen\n", encoding="utf-8")
    assert read_text(path) == "Visit kitchen\n"


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_a_device_is_refused_without_reading_it(device: str) -> None:
    with pytest.raises(FileProblem) as caught:
        read_text(device)
    assert caught.value.code == "file-not-regular"
    assert "a device" in str(caught.value)


def test_a_symlink_to_a_device_is_refused(tmp_path: Path) -> None:
    link = tmp_path / "map.yaml"
    link.symlink_to("/dev/zero")
    with pytest.raises(FileProblem, match="not a regular file"):
        read_text(link)


def test_a_fifo_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.spec"
    os.mkfifo(fifo)
    with pytest.raises(FileProblem, match="a pipe"):
        read_text(fifo)


def test_a_directory_is_refused(tmp_path: Path) -> None:
    with pytest.raises(FileProblem, match="a directory"):
        read_text(tmp_path)


def test_a_file_over_the_cap_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "big.spec"
    path.write_bytes(b"x" * 101)
    assert read_text(path, ReadLimits(max_bytes=101)) == "x" * 101
    with pytest.raises(FileProblem) as caught:
        read_text(path, ReadLimits(max_bytes=100))
    assert caught.value.code == "file-too-large"
    assert "HINDSIGHT_MAX_FILE_MB" in str(caught.value)


def test_a_proc_file_is_capped_by_what_is_read_not_its_stated_size() -> None:
    # /proc files say size 0; the cap holds because reading stops at cap + 1 bytes
    with pytest.raises(FileProblem, match="larger than"):
        read_text("/proc/self/maps", ReadLimits(max_bytes=10))


def test_binary_content_is_refused_with_its_offset(tmp_path: Path) -> None:
    path = tmp_path / "x.slugsin"
    path.write_bytes(b"[INPUT]\n\x89PNG")
    with pytest.raises(FileProblem, match=r"byte 0x89 at offset 8"):
        read_text(path)
    path.write_bytes(b"[INPUT]\n\x00\x00")
    with pytest.raises(FileProblem, match="NUL byte at offset 8"):
        read_text(path)


def test_the_root_confines_paths_and_links(tmp_path: Path) -> None:
    root = tmp_path / "project"
    (root / "maps").mkdir(parents=True)
    inside = root / "maps" / "m.map.yaml"
    inside.write_text("regions: []\n", encoding="utf-8")
    outside = tmp_path / "secret.txt"
    outside.write_text("secret\n", encoding="utf-8")
    (root / "link.yaml").symlink_to(outside)
    limits = ReadLimits(root=root)
    assert read_text(root / "specs" / ".." / "maps" / "m.map.yaml", limits, confined=True) == "regions: []\n"
    for escape in (root / ".." / "secret.txt", root / "link.yaml", Path("/etc/passwd")):
        with pytest.raises(FileProblem) as caught:
            read_text(escape, limits, confined=True)
        assert caught.value.code == "path-outside-root"
        assert "secret" not in caught.value.message.replace("secret.txt", "")
    assert confine(outside, None) == outside.resolve()


def test_limits_come_from_the_environment(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", "0.5")
    monkeypatch.setenv("HINDSIGHT_ROOT", str(tmp_path))
    limits = limits_from_environment()
    assert limits.max_bytes == 512 * 1024
    assert limits.root == tmp_path.resolve()
    assert limits_from_environment(root="/").root == Path("/")
    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", "lots")
    with pytest.raises(ValueError, match="number of megabytes"):
        limits_from_environment()


def test_a_file_problem_is_an_os_error_with_strerror(tmp_path: Path) -> None:
    try:
        read_text(tmp_path)
    except OSError as error:  # callers that report unreadable files report these the same way
        assert error.strerror is not None and "directory" in error.strerror


@pytest.mark.parametrize("cap", ["lots", "0", "-2", "nan", "inf", "1e30", "1048576"])
def test_a_malformed_cap_is_a_limits_error(monkeypatch: pytest.MonkeyPatch, cap: str) -> None:
    from hindsight.compiler.files import LimitsError

    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", cap)
    with pytest.raises(LimitsError, match="HINDSIGHT_MAX_FILE_MB must be a number of megabytes"):
        limits_from_environment()


def test_root_given_stops_on_a_malformed_cap_as_a_usage_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from hindsight.compiler.files import root_given

    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", "many")
    with pytest.raises(SystemExit) as stopped, root_given(None):
        pytest.fail("the block must not run")
    assert stopped.value.code == 2
    assert (
        capsys.readouterr().err
        == "hindsight: error: HINDSIGHT_MAX_FILE_MB must be a number of megabytes, not 'many'\n"
    )


def test_read_referenced_keeps_to_the_root_and_the_cap(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    from hindsight.compiler.files import read_referenced, root_given

    inside, outside = tmp_path / "in", tmp_path / "out.yaml"
    inside.mkdir()
    (inside / "m.yaml").write_text("regions: []\n", encoding="utf-8")
    outside.write_text("x" * 2000, encoding="utf-8")
    with root_given(inside):
        assert read_referenced(inside / "m.yaml") == "regions: []\n"
        with pytest.raises(FileProblem) as caught:
            read_referenced(inside / ".." / "out.yaml")
        assert caught.value.code == "path-outside-root"
    monkeypatch.setenv("HINDSIGHT_MAX_FILE_MB", "0.001")
    with pytest.raises(FileProblem) as caught:
        read_referenced(outside)
    assert caught.value.code == "file-too-large"
