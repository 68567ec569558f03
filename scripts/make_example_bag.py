#!/usr/bin/env python3
"""Write the bundled example bag (constant-q climb, alpha sweep) into hipex_ros/data/bags/."""

import argparse
import pathlib
import shutil
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from hipex_ros.bag.example import (  # noqa: E402
    EXAMPLE_BAG, MESSAGES, RATE_HZ, write_example_bag)


def main(argv=None):
    """Write the example bag (deterministic: the same bytes on every run)."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("-o", "--output", type=pathlib.Path,
                        default=ROOT / "hipex_ros" / "data" / "bags" / EXAMPLE_BAG,
                        help="bag directory to write (replaced if it holds a bag)")
    parser.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap")
    args = parser.parse_args(argv)
    out = args.output
    if out.exists():
        known = {"metadata.yaml", f"{out.name}.mcap", f"{out.name}.db3"}
        if not out.is_dir() or not {p.name for p in out.iterdir()} <= known:
            print(f"{out}: exists and is not a bag written by this script; not replacing it",
                  file=sys.stderr)
            return 2
        shutil.rmtree(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_example_bag(out, storage=args.storage)
    size = sum(p.stat().st_size for p in out.iterdir())
    print(f"{out}: {MESSAGES} flight_state messages at {RATE_HZ:g} Hz ({args.storage}, "
          f"{size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
