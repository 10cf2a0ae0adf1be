"""The manifest's git state: commit and dirtiness from one ``git status`` call."""

import subprocess
from pathlib import Path

from topocli.runs import _git_state


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-C", str(repo), *args], check=True, capture_output=True,
                          text=True).stdout.strip()


def test_outside_a_repository_nothing_is_claimed(tmp_path):
    assert _git_state(tmp_path) == {"commit": None, "dirty": None}


def test_commit_and_dirtiness_follow_the_checkout(tmp_path):
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "config", "user.email", "t@example.org")
    _git(tmp_path, "config", "user.name", "t")
    (tmp_path / "a.txt").write_text("one\n")
    assert _git_state(tmp_path) == {"commit": None, "dirty": True}  # no commit yet, a new file
    _git(tmp_path, "add", "a.txt")
    _git(tmp_path, "commit", "-q", "-m", "first")
    head = _git(tmp_path, "rev-parse", "HEAD")
    assert _git_state(tmp_path) == {"commit": head, "dirty": False}
    (tmp_path / "a.txt").write_text("two\n")
    assert _git_state(tmp_path) == {"commit": head, "dirty": True}
