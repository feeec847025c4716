"""Load/instantiate/free cycles of the packaged FMUs leak nothing under valgrind (scripts/valgrind_fmu.sh).

The acceptance count is 1,000 cycles (`scripts/valgrind_fmu.sh 1000`, about 18 minutes on the 2-core CI
machine: each cycle dlopens a 16 MB library under valgrind). The test command runs FMU_VALGRIND_CYCLES cycles,
100 by default, to stay inside the CI time budget. Every cycle loads, instantiates, provokes an illegal call
and frees; every 10th round over the four FMUs (VALGRIND_FULL_EVERY) also initialises, steps and round-trips an
FMU state — BipedGait solves its walk at initialisation, about 10 s per cycle under valgrind."""
import os
import shutil
import subprocess


def test_fmu_cycles_leak_nothing_under_valgrind(cli, root):
    assert shutil.which("valgrind"), "valgrind missing: scripts/setup.sh installs it"
    cycles = os.environ.get("FMU_VALGRIND_CYCLES", "100")
    env = dict(os.environ, BIPED_COSIM_BIN=str(cli))
    r = subprocess.run([str(root / "scripts" / "valgrind_fmu.sh"), cycles], cwd=root, env=env,
                       capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"{cycles} load/instantiate/free cycles over 4 FMUs" in r.stdout, r.stdout + r.stderr
