"""A FIFO given to read_exr or compare raises at once instead of blocking (issue 29, item 10;
docs/robustness.md, "Errors and exit codes"). The FIFO is made in tmp_path."""
import os
import subprocess
import sys


def test_fifo_is_refused_at_once(tmp_path):
    fifo = tmp_path / "f.exr"
    os.mkfifo(fifo)
    # In a child with a timeout: the bug was a read that blocks forever.
    code = ("import rendeq, sys\n"
            "for f in (rendeq.read_exr, lambda p: rendeq.compare(p, p)):\n"
            "    try:\n        f(sys.argv[1])\n    except Exception as e:\n        print(type(e).__name__, e)\n")
    p = subprocess.run([sys.executable, "-c", code, str(fifo)], capture_output=True, text=True, timeout=30)
    lines = p.stdout.splitlines()
    assert len(lines) == 2, p.stdout + p.stderr
    for line in lines:
        assert "cannot open the image: it is not a regular file (a FIFO)" in line
