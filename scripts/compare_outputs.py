#!/usr/bin/env python3
"""Compares two output trees of the main job (scripts/reproduce.sh), file by file.

Usage: scripts/compare_outputs.py BEFORE AFTER [--quiet]

Every file present in either tree is compared byte for byte, with three exceptions for what is not a
result: files that are wall-clock measurements (usage.txt, timing.txt) are listed but not compared; in JSON
files the members named `wall_time*` (a run's own timing) are left out, and every other byte is compared; in
text files (.txt, .md) the tree's own path is replaced by `OUT` first (summaries name their output folder).
A `.fmu` / `.ssp` is compared member by member (zip timestamps are not content), its compiled binaries by name
only (they change with any change of the code). `report.md` is prose written
from the results and is compared too, but reported apart (`--prose-may-differ` excuses it). Prints one line
per differing or missing file and a summary; exits 1 when any compared file differs or is missing.
"""
import argparse
import hashlib
import json
import sys
import zipfile
from pathlib import Path

# Files whose content is a wall-clock measurement: listed, not compared.
TIMED = {"usage.txt", "timing.txt"}


def digest_zip(p: Path) -> str:
    """Members by name and content; the compiled binaries (`binaries/`) by name only: they change with any
    change of the code (and carry the build path in their debug info), the results they give are what the
    other files of the tree compare. An FMU inside an SSP is digested the same way."""
    h = hashlib.sha256()
    with zipfile.ZipFile(p) as z:
        for name in sorted(z.namelist()):
            data = z.read(name)
            if name.startswith("binaries/"):
                data = b""
            elif name.endswith(".fmu"):
                import io
                with zipfile.ZipFile(io.BytesIO(data)) as inner:
                    sub = hashlib.sha256()
                    for n in sorted(inner.namelist()):
                        d = b"" if n.startswith("binaries/") else inner.read(n)
                        sub.update(n.encode() + b"\0" + hashlib.sha256(d).digest())
                    data = sub.digest()
            h.update(name.encode() + b"\0" + hashlib.sha256(data).digest())
    return h.hexdigest()


def drop_wall(x):
    if isinstance(x, dict):
        return {k: drop_wall(v) for k, v in x.items() if not k.startswith("wall_time")}
    if isinstance(x, list):
        return [drop_wall(v) for v in x]
    return x


def digest(p: Path, root: Path) -> str:
    if p.suffix in (".fmu", ".ssp"):
        try:
            return digest_zip(p)
        except zipfile.BadZipFile:
            pass
    data = p.read_bytes()
    if p.suffix == ".json":
        try:
            text = data.decode()
            if "wall_time" in text:
                data = json.dumps(drop_wall(json.loads(text)), sort_keys=False).encode()
        except (UnicodeDecodeError, json.JSONDecodeError):
            pass
    elif p.suffix in (".txt", ".md"):
        data = data.replace(str(root.resolve()).encode(), b"OUT").replace(str(root).encode(), b"OUT")
    return hashlib.sha256(data).hexdigest()


def tree(root: Path) -> dict:
    return {str(p.relative_to(root)): p for p in sorted(root.rglob("*")) if p.is_file()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--prose-may-differ", action="store_true",
                    help="report.md may differ (it is prose written from the results); still listed")
    a = ap.parse_args()
    for d in (a.before, a.after):
        if not d.is_dir():
            print(f"compare_outputs: {d} is not a directory", file=sys.stderr)
            return 2
    b, c = tree(a.before), tree(a.after)
    counts = {}
    bad = 0
    for rel in sorted(set(b) | set(c)):
        ext = Path(rel).suffix or "(none)"
        kind = "timed" if Path(rel).name in TIMED else ext
        if rel not in b or rel not in c:
            print(f"only in {'after' if rel in c else 'before'}: {rel}")
            bad += 1
            continue
        if kind == "timed":
            counts.setdefault(("timed", "not compared"), 0)
            counts[("timed", "not compared")] += 1
            continue
        same = digest(b[rel], a.before) == digest(c[rel], a.after)
        counts.setdefault((ext, "identical" if same else "different"), 0)
        counts[(ext, "identical" if same else "different")] += 1
        if not same:
            excused = a.prose_may_differ and Path(rel).name == "report.md"
            bad += 0 if excused else 1
            print(f"differs{' (prose, excused)' if excused else ''}: {rel}")
    for (ext, verdict), n in sorted(counts.items()):
        print(f"{n:5d} {ext:8s} {verdict}")
    print("identical" if bad == 0 else f"{bad} file(s) differ or are missing")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
