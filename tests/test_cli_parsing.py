"""What the ``fes`` command line itself refuses: an option a sub-command does not know is that sub-command's
usage error (its usage line, its name in the error, exit code 2), not the top-level ``usage: fes``."""

from __future__ import annotations

import pytest

from fes.cli import main


@pytest.mark.parametrize("argv, prog", [
    (["benchmark", "--runs", "4"], "fes benchmark"),
    (["check-design", "X", "--runz", "3"], "fes check-design"),
    (["campaign", "run", "qa_small", "--runs", "3", "-o", "x.h5"], "fes campaign run"),
    (["campaign", "status", "x.h5", "--runs", "3"], "fes campaign status"),
    (["db", "show", "--zz", "r"], "fes db show"),
    (["simulate", "sc_fault_free", "-o", "x.h5", "--nosuch"], "fes simulate"),
])
def test_an_unknown_option_is_the_sub_commands_usage_error(argv, prog, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f"usage: {prog} "), err
    assert f"{prog}: error: unrecognized arguments: " in err, err
    assert "usage: fes [-h]" not in err, err
