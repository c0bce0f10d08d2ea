"""``python -m adaseg``: the command line (see adaseg.cli)."""

from .cli import entry_point

if __name__ == "__main__":
    entry_point()
