"""docs/blocks.md: its block, record type and scenario load and fly as the page says, from files of the reader's
own, the block given with --plugin (in this process: the kernels it flies are those the other tests load)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import h5py
import numpy as np

from fes.cli import main

PAGE = (Path(__file__).resolve().parents[1] / "docs" / "blocks.md").read_text(encoding="utf-8")


def test_the_page_s_block_flies_in_its_scenario(tmp_path, monkeypatch, capsys):
    from fes.db import shipped_database_dir

    (python,) = re.findall(r"```python\n(.*?)```", PAGE, flags=re.S)
    xml = next(b for b in re.findall(r"```xml\n(.*?)```", PAGE, flags=re.S) if "<catalogue>" in b)
    (tmp_path / "my_blocks.py").write_text(python)
    (tmp_path / "mine.xml").write_text(xml)
    (tmp_path / "fesdb").symlink_to(shipped_database_dir())
    commands = next(b for b in re.findall(r"```bash\n(.*?)```", PAGE, flags=re.S) if "fes simulate" in b)
    for line in commands.replace("\\\n", " ").splitlines():
        argv = shlex.split(line)[1:]
        if argv[0] == "simulate":  # shorter, as the page's flight would take a minute here
            argv = [a if a != "20" else "2" for a in argv]
        monkeypatch.chdir(tmp_path)
        assert main(argv) == 0, (line, capsys.readouterr().err[-2000:])
    with h5py.File(tmp_path / "lag.h5", "r") as f:
        gyro, lag = f["signals/sen_p.measured"][()], f["signals/p_lag.y"][()]
    assert gyro.shape == lag.shape == (4, 101) and (tmp_path / "lag.png").is_file()
    # the lag follows the gyro, behind it: smoother, and no larger than its largest value
    assert np.abs(np.diff(lag, axis=1)).max() < np.abs(np.diff(gyro, axis=1)).max()
    assert np.abs(lag).max() <= np.abs(gyro).max() + 1e-9
