"""``python -m orchestrate.sweep ...``: the sweep command on its own (same as ``orchestrate sweep``)."""

import argparse
import sys

from .command import register


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="orchestrate")
    subparsers = parser.add_subparsers(dest="command", required=True)
    register(subparsers)
    args = parser.parse_args(["sweep", *(sys.argv[1:] if argv is None else argv)])
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
