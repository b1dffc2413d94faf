"""The newest glibc symbol version each shared library in a wheel or an FMU (or a shared
library given directly) needs, read with ``objdump -T``; exits 1 if any needs more than
``--max``.

    python python/tools/glibc_needed.py --max 2.17 dist/fullcar-*.whl car.fmu
"""

import argparse
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path


def versions(library: Path) -> set:
    """The glibc versions the library's dynamic symbols name, as tuples of ints."""
    table = subprocess.run(["objdump", "-T", str(library)], check=True, capture_output=True, text=True).stdout
    return {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", table)}


def libraries(path: Path, scratch: Path) -> list:
    """The shared libraries in ``path``: a wheel's or an FMU's (both zip archives), extracted
    into ``scratch``, or ``path``."""
    if path.suffix not in (".whl", ".fmu"):
        return [path]
    with zipfile.ZipFile(path) as archive:
        names = [n for n in archive.namelist() if n.endswith(".so") or ".so." in n]
        for name in names:
            archive.extract(name, scratch / path.name)
    return [scratch / path.name / n for n in names]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max", required=True, help="the newest glibc allowed, e.g. 2.17")
    parser.add_argument("paths", nargs="+", type=Path)
    args = parser.parse_args()
    allowed = tuple(int(p) for p in args.max.split("."))
    failed = False
    with tempfile.TemporaryDirectory() as scratch:
        for path in args.paths:
            found = libraries(path, Path(scratch))
            if not found:
                print(f"{path}: no shared library in it", file=sys.stderr)
                failed = True
            for library in found:
                newest = max(versions(library), default=(0,))
                text = ".".join(map(str, newest))
                ok = newest <= allowed
                print(f"{library.name}: needs glibc {text} ({'ok' if ok else 'newer than ' + args.max})")
                failed |= not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
