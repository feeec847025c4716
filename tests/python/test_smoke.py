"""The CLI runs and answers --help (guards the host-test harness itself)."""
import subprocess


def test_cli_help(cli):
    out = subprocess.run([str(cli), "--help"], capture_output=True, text=True, check=True)
    assert "gait" in out.stdout
