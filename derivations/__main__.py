"""``python -m derivations``: regenerate granvisc/_generated; ``--check``: fail if it is stale.

``--check`` uses the standard library only (hashes in the file headers);
``--verify`` re-runs the derivations in memory and compares the text (needs SymPy).
"""

import argparse
import sys
import time

from . import _manifest


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m derivations", description=__doc__)
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--check", action="store_true", help="exit 1 if the generated code is stale or edited (fast, no SymPy)")
    g.add_argument("--verify", action="store_true", help="re-derive in memory and compare with the committed files (slow)")
    args = ap.parse_args(argv)
    if args.check:
        problems = _manifest.check()
        for p in problems:
            print(p, file=sys.stderr)
        if not problems:
            print(f"generated code is current ({len(_manifest.TARGETS)} files)")
        return 1 if problems else 0
    from . import codegen

    t = time.perf_counter()
    if args.verify:
        bad = codegen.verify()
        for name in bad:
            print(f"granvisc/_generated/{name}: differs from a fresh derivation", file=sys.stderr)
        print(f"verified in {time.perf_counter() - t:.1f} s")
        return 1 if bad else 0
    changed = codegen.write()
    print(f"derived and rendered in {time.perf_counter() - t:.1f} s; "
          + (f"rewrote {', '.join(changed)}" if changed else "nothing changed"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
