"""Fuzz the ``.fis`` reader (``fuzzypass.fuzzy.loads``, then ``dumps`` and back) with atheris.

Run: ``python tests/fuzz/fuzz_fis.py -max_total_time=60 build/fuzz/fis tests/fuzz/corpus/fis``
(new inputs go to the first folder; ``make fuzz`` does this for every target).
"""

import sys

if __name__ == "__main__":  # run as a script, this folder is on sys.path
    from _harness import run

    run("fis", sys.argv)
