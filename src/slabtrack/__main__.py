"""``python -m slabtrack``: the ``slabtrack`` command, through the console entry point."""

from slabtrack._entry import main

main()
