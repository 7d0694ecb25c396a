"""``python -m disk_cover COMMAND ...``: see :mod:`disk_cover.commands`."""

from disk_cover.commands import main

if __name__ == "__main__":
    raise SystemExit(main())
