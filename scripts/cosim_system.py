#!/usr/bin/env python3
"""Runs an SSP 1.0 system (e.g. CarryPayload.ssp of `biped-cosim ssp`) in an existing co-simulation master and
writes every output of every component as CSV.

    python cosim_system.py run --master ecospy|libcosim --ssp FILE.ssp --out RESULT.csv
                               [--step H] [--stop T] [--record-every N] [--log FILE]

Masters (installed from PyPI, pinned in scripts/requirements.txt):
- ecospy 0.7.2 (Ecos): FMI 2 and FMI 3, reads the SSP and its ParameterSet (`init(parameter_set=...)`); stepped
  with `step(n)` (its `step_until` stops one step short).
- libcosimpy 0.0.6 (Open Simulation Platform libcosim): FMI 2 only (an FMI 3 FMU crashes it, so the FMI
  version of every FMU of the SSP is checked first and an FMI 3 system is refused); reads the SSP with the
  first ParameterSet of each component; recorded with a last-value observer.

The master runs in a child process of this script, with its log piped here, because neither master stops on an
FMU error by itself: ecos logs the FMU's message at debug level and goes on stepping a terminated FMU, libcosim
throws in a worker thread and aborts its process. This script reads the log, stops the child at the first FMU
error and reports the FMU's own message (exit code 1); a child killed by a signal is reported as such (exit
code 1), never as a result. The CSV is written to a temporary file and renamed only after a clean run.

Exit codes: 0 success, 1 the simulation failed (FMU error, master error, crash), 2 bad usage or a master that
is not installed.
"""
import argparse
import importlib.util
import io
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
import zipfile

MASTERS = {
    "ecospy": {"module": "ecospy", "pip": "ecospy==0.7.2", "fmi": ("2.0", "3.0")},
    "libcosim": {"module": "libcosimpy", "pip": "libcosimpy==0.0.6", "fmi": ("2.0",)},
}
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
# FMU messages in the masters' logs:
#   ecos FMI 2: "[...] [ecos] [debug] [/tmp/.../resources/KubirArm.fmu] fmi2Error fmi2SetReal: variable ..."
#   ecos FMI 3: "[...] [ecos] [debug] [left] Error fmi3SetFloat64: variable ..."
#   libcosim:   "[...] [error]   [FMI status=error, category=logStatusError] fmi2SetReal: variable ..."
FMU_MESSAGE = [
    re.compile(r"\[ecos\] \[\w+\] \[(?P<src>[^\]]+)\] (?:fmi[23])?(?P<status>Error|Fatal|Discard) (?P<msg>.*)$"),
    re.compile(r"\[FMI status=(?P<status>error|fatal|discard)[^\]]*\] (?P<msg>.*)$"),
]
MASTER_ERROR = re.compile(r"\[(error|critical|fatal)\]\s*(?P<msg>.*)$|what\(\):\s*(?P<what>.*)$")


class UsageError(Exception):
    pass


# ------------------------------------------------------------------------------------------------ the SSP


class Component:
    def __init__(self, name, source):
        self.name = name
        self.source = source
        self.connectors = []  # (name, kind, type, unit)
        self.fmi_version = None
        self.parameter_sets = []


def read_ssp(path):
    """Components, connectors, ParameterSet names, FMI versions and DefaultExperiment of an .ssp file."""
    if not os.path.isfile(path):
        raise UsageError(f"SSP file {path} not found")
    try:
        z = zipfile.ZipFile(path)
    except zipfile.BadZipFile as e:
        raise UsageError(f"{path} is not an SSP (zip) file: {e}")
    with z:
        try:
            root = ET.fromstring(z.read("SystemStructure.ssd"))
        except KeyError:
            raise UsageError(f"{path} has no SystemStructure.ssd")
        version = root.get("version")
        if version != "1.0":
            raise UsageError(f"{path}: SSP version {version!r}, this driver reads 1.0")
        comps = []
        for c in root.find("ssd:System", NS).find("ssd:Elements", NS).findall("ssd:Component", NS):
            comp = Component(c.get("name"), c.get("source"))
            for k in c.find("ssd:Connectors", NS) or []:
                ty = next(iter(k), None)
                tname = ty.tag.split("}")[1] if ty is not None else "Real"
                comp.connectors.append((k.get("name"), k.get("kind"), tname, ty.get("unit") if ty is not None else None))
            for b in c.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
                src = b.get("source")
                if src:
                    ps = ET.fromstring(z.read(src))
                    comp.parameter_sets.append(ps.get("name"))
            try:
                with zipfile.ZipFile(io.BytesIO(z.read(comp.source))) as fmu:
                    md = ET.fromstring(fmu.read("modelDescription.xml"))
                    comp.fmi_version = md.get("fmiVersion")
            except KeyError:
                raise UsageError(f"{path}: component {comp.name} refers to {comp.source}, which is not in the SSP")
            comps.append(comp)
        de = root.find("ssd:DefaultExperiment", NS)
        start = float(de.get("startTime", 0.0)) if de is not None else 0.0
        stop = float(de.get("stopTime")) if de is not None and de.get("stopTime") else None
        step = None
        if de is not None:
            for a in de.iter():
                if a.tag.endswith("FixedStepAlgorithm") and a.get("baseStepSize"):
                    step = float(a.get("baseStepSize"))
    return comps, start, stop, step


def recorded(comps):
    """(component, variable, type, unit) of every output, in SSD order."""
    return [(c.name, n, t, u) for c in comps for (n, kind, t, u) in c.connectors if kind == "output"]


# ------------------------------------------------------------------------------------------------ worker


def progress(master, t, stop, last=[0.0]):
    now = time.monotonic()
    if now - last[0] > 2.0 or t >= stop - 1e-12:
        last[0] = now
        print(f"progress: {master} t = {t:.3f} / {stop:.3f} s ({100.0 * t / stop:.0f} %)", file=sys.stderr, flush=True)


def header(vars_):
    return ["time [s]"] + [f"{c}.{n} [{u}]" if u else f"{c}.{n}" for (c, n, _, u) in vars_]


def fmt(x):
    if isinstance(x, bool):
        return "1" if x else "0"
    return repr(float(x)) if isinstance(x, float) else str(x)


def worker_ecospy(args, comps, vars_):
    from ecospy import EcosLib, EcosSimulation

    # FMU messages reach the ecos log only at debug level.
    EcosLib.set_log_level("debug")
    sets = [s for c in comps for s in c.parameter_sets]
    with EcosSimulation(ssp_path=args.ssp, step_size=args.step) as sim:
        ok = sim.init(start_time=args.start, parameter_set=sets[0] if sets else None)
        if not ok:
            raise RuntimeError("ecos: init failed")
        getters = []
        for c, n, t, _ in vars_:
            ident = f"{c}::{n}"
            getters.append((sim.get_real if t == "Real" else sim.get_integer if t == "Integer" else sim.get_bool, ident))
        n_steps = int(round((args.stop - args.start) / args.step))
        with open(args.out, "w") as f:
            f.write(",".join(header(vars_)) + "\n")
            # the initial values (libcosim's observer has none before its first step)
            f.write(",".join([fmt(sim.get_time())] + [fmt(g(i)) for g, i in getters]) + "\n")
            for k in range(1, n_steps + 1):
                t = sim.step(1)
                if k % args.record_every == 0 or k == n_steps:
                    f.write(",".join([fmt(t)] + [fmt(g(i)) for g, i in getters]) + "\n")
                progress("ecospy", t, args.stop)
        sim.terminate()


def worker_libcosim(args, comps, vars_):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    # Discard messages of the FMUs reach the libcosim log only at debug level.
    log_output_level(CosimLogLevel.DEBUG)
    h_ns = int(round(args.step * 1e9))
    ex = CosimExecution.from_ssp_file(args.ssp, step_size=h_ns)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {}
    for c in comps:
        refs[c.name] = {v.name.decode(): v.reference for v in ex.slave_variables(index[c.name])}
    # One observer call per component and type.
    groups = {}
    for col, (c, n, t, _) in enumerate(vars_):
        groups.setdefault((c, t), []).append((col, refs[c][n]))
    reader = {"Real": obs.last_real_values, "Integer": obs.last_integer_values, "Boolean": obs.last_boolean_values}
    n_steps = int(round((args.stop - args.start) / args.step))
    with open(args.out, "w") as f:
        f.write(",".join(header(vars_)) + "\n")
        row = [None] * len(vars_)
        for k in range(1, n_steps + 1):
            if not ex.step(1):
                from libcosimpy._internal import get_last_error_message

                raise RuntimeError(f"libcosim: step {k} failed: {get_last_error_message()}")
            if k % args.record_every == 0 or k == n_steps:
                t = ex.status().current_time * 1e-9
                for (c, ty), cols in groups.items():
                    vals = reader[ty](index[c], [r for _, r in cols])
                    for (col, _), v in zip(cols, vals):
                        row[col] = v
                f.write(",".join([fmt(t)] + [fmt(v) for v in row]) + "\n")
                progress("libcosim", t, args.stop)


def worker(args):
    comps, _, _, _ = read_ssp(args.ssp)
    vars_ = recorded(comps)
    print(f"progress: {args.master} loading {args.ssp} ({len(comps)} components, {len(vars_)} outputs recorded)", file=sys.stderr, flush=True)
    try:
        {"ecospy": worker_ecospy, "libcosim": worker_libcosim}[args.master](args, comps, vars_)
    except Exception as e:  # reported by the parent as a master error
        print(f"worker-error: {type(e).__name__}: {e}", flush=True)
        return 1
    return 0


# ------------------------------------------------------------------------------------------------ parent


def check_master(master):
    m = MASTERS[master]
    if importlib.util.find_spec(m["module"]) is None:
        raise UsageError(
            f"master {master} is not installed in {sys.executable}: install it with "
            f"`{sys.executable} -m pip install {m['pip']}` (pinned in scripts/requirements.txt)"
        )
    probe = subprocess.run([sys.executable, "-c", f"import {m['module']}.{ 'lib' if master == 'ecospy' else '_internal'}"], capture_output=True, text=True)
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ["?"])[-1]
        hint = " (ecospy needs the TBB runtime: apt-get install libtbb12)" if "libtbb" in last else ""
        raise UsageError(f"master {master} is installed but cannot be loaded: {last}{hint}")


def run(args):
    if args.master not in MASTERS:
        raise UsageError(f"unknown master {args.master!r}: one of {', '.join(MASTERS)}")
    comps, start, stop, step = read_ssp(args.ssp)
    m = MASTERS[args.master]
    for c in comps:
        if c.fmi_version not in m["fmi"]:
            raise UsageError(
                f"{args.master} cannot run {os.path.basename(args.ssp)}: component {c.name} ({c.source}) is an FMI "
                f"{c.fmi_version} FMU and {args.master} supports FMI {' and '.join(m['fmi'])} only"
                + (" (libcosim 0.0.6 crashes on FMI 3 FMUs); use the FMI 2 variant or --master ecospy" if args.master == "libcosim" else "")
            )
    check_master(args.master)
    args.start = start if args.start is None else args.start
    args.stop = stop if args.stop is None else args.stop
    args.step = step if args.step is None else args.step
    if args.stop is None:
        raise UsageError("the SSP has no DefaultExperiment stopTime: pass --stop")
    if args.step is None or not (args.step > 0 and math.isfinite(args.step)):
        raise UsageError(f"communication step {args.step} s must be > 0 (pass --step)")
    if not args.stop > args.start:
        raise UsageError(f"stop time {args.stop} s must be after the start time {args.start} s")
    if args.record_every < 1:
        raise UsageError(f"--record-every {args.record_every} must be >= 1")

    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".cosim_system-", suffix=".csv", dir=os.path.dirname(out))
    os.close(fd)
    cmd = [sys.executable, os.path.abspath(__file__), "worker", "--master", args.master, "--ssp", os.path.abspath(args.ssp),
           "--out", tmp, "--start", repr(args.start), "--stop", repr(args.stop), "--step", repr(args.step),
           "--record-every", str(args.record_every)]
    print(f"cosim_system: {args.master} runs {args.ssp} from {args.start} s to {args.stop} s, step {args.step} s", file=sys.stderr, flush=True)
    t0 = time.monotonic()
    child = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, errors="replace",
                             start_new_session=True)
    fmu_errors, master_errors, log_lines = [], [], []
    stopped = threading.Event()  # a stop was scheduled
    killed = threading.Event()  # this script stopped the child

    def kill_soon():
        # Let the master write the rest of its messages, then stop it (the child only, by its pid).
        time.sleep(0.5)
        if child.poll() is None:
            killed.set()
            child.kill()

    for line in child.stdout:
        line = line.rstrip("\n")
        log_lines.append(line)
        if line.startswith("progress: "):
            print(line[len("progress: "):], file=sys.stderr, flush=True)
            continue
        for rx in FMU_MESSAGE:
            mm = rx.search(line)
            if mm:
                msg = mm.group("msg").strip()
                src = mm.groupdict().get("src")
                who = os.path.basename(src) if src else "FMU"
                entry = f"{who}: {mm.group('status').lower()}: {msg}"
                # Calls after the first failure only repeat that the instance is terminated.
                if "Illegal call sequence" not in msg or not fmu_errors:
                    if entry not in fmu_errors:
                        fmu_errors.append(entry)
                if len(fmu_errors) == 1 and not stopped.is_set():
                    stopped.set()
                    threading.Thread(target=kill_soon, daemon=True).start()
                break
        else:
            if line.startswith("worker-error: "):
                master_errors.append(line[len("worker-error: "):])
                continue
            me = MASTER_ERROR.search(line)
            # FMI Library flags the independent variable `time` for having no start value, which FMI 2.0
            # does not allow it to have; the FMU loads regardless.
            if me and "Start attribute is required" not in line:
                master_errors.append((me.group("msg") or me.group("what") or "").strip())
    rc = child.wait()
    elapsed = time.monotonic() - t0
    if args.log:
        with open(args.log, "w") as f:
            f.write("\n".join(log_lines) + "\n")
    failed = rc != 0 or fmu_errors
    if failed:
        try:
            os.remove(tmp)
        except OSError:
            pass
        lines = [f"error: the system did not run through in {args.master} ({os.path.basename(args.ssp)})"]
        if fmu_errors:
            lines.append("the FMUs reported, through the master's log:")
            lines += [f"  {e}" for e in fmu_errors]
        if killed.is_set():
            lines.append(f"(this driver stopped {args.master} after the first FMU error: the master itself goes on)")
        elif rc < 0:
            name = signal.Signals(-rc).name if -rc in signal.Signals._value2member_map_ else str(-rc)
            lines.append(f"the {args.master} process died from signal {name}")
        elif rc > 0:
            lines.append(f"the {args.master} process exited with code {rc}")
        if master_errors:
            lines.append("master messages:")
            lines += [f"  {e}" for e in dict.fromkeys(master_errors)]
        if rc > 0 and not fmu_errors and not master_errors:
            lines += ["last lines of the master's output:"] + [f"  {l}" for l in log_lines[-15:]]
        print("\n".join(lines), file=sys.stderr, flush=True)
        return 1
    os.chmod(tmp, 0o644)
    os.replace(tmp, out)
    print(f"cosim_system: wrote {out} ({args.master}, {elapsed:.1f} s wall)", file=sys.stderr, flush=True)
    return 0


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("run", "worker"):
        s = sub.add_parser(name, help="run an SSP in a master" if name == "run" else argparse.SUPPRESS)
        s.add_argument("--master", required=True, help="ecospy or libcosim")
        s.add_argument("--ssp", required=True, help="the .ssp file")
        s.add_argument("--out", required=True, help="result CSV (all outputs, units in the header)")
        s.add_argument("--start", type=float, default=None, help="start time (s; default: the SSP's DefaultExperiment)")
        s.add_argument("--stop", type=float, default=None, help="stop time (s; default: the SSP's DefaultExperiment)")
        s.add_argument("--step", type=float, default=None, help="communication step (s; default: the SSP's annotation)")
        s.add_argument("--record-every", type=int, default=1, help="record every N-th communication point")
        if name == "run":
            s.add_argument("--log", default=None, help="write the master's full log to this file")
    args = p.parse_args(argv)
    try:
        return worker(args) if args.cmd == "worker" else run(args)
    except UsageError as e:
        print(f"error: {e}", file=sys.stderr, flush=True)
        return 2


if __name__ == "__main__":
    sys.exit(main())
